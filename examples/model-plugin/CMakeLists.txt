# An incal model plugin built outside incal's tree, against the installed SDK:
#   cmake -S examples/model-plugin -B build-plugin -DCMAKE_PREFIX_PATH=<incal prefix>
#   cmake --build build-plugin
#   incal plugins --plugin-path build-plugin/lib/incal/plugins
cmake_minimum_required(VERSION 3.25)
project(incal_example_model_plugin LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
find_package(incal REQUIRED)
incal_add_model_plugin(example-scale-bias scale_bias.cc)

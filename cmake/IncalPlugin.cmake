# incal_add_model_plugin(NAME source...) / incal_add_solver_plugin(NAME source...)
#
# Builds a plugin shared library named incal_<kind>_<NAME>.so into the
# build tree's lib/incal/plugins/ and installs it to the same place under
# the prefix. Symbols are hidden except the entry point. Used by incal's own
# tree and, through find_package(incal), by plugins built outside it.
if(NOT DEFINED INCAL_PLUGIN_OUTPUT_DIR)
  set(INCAL_PLUGIN_OUTPUT_DIR "${CMAKE_BINARY_DIR}/lib/incal/plugins")
endif()
if(NOT DEFINED INCAL_PLUGIN_SUBDIR)
  include(GNUInstallDirs)
  set(INCAL_PLUGIN_SUBDIR "${CMAKE_INSTALL_LIBDIR}/incal/plugins")
endif()
function(_incal_add_plugin kind name)
  set(target incal_${kind}_${name})
  add_library(${target} MODULE ${ARGN})
  set_target_properties(${target} PROPERTIES
    PREFIX ""
    OUTPUT_NAME "incal_${kind}_${name}"
    LIBRARY_OUTPUT_DIRECTORY "${INCAL_PLUGIN_OUTPUT_DIR}"
    CXX_VISIBILITY_PRESET hidden
    VISIBILITY_INLINES_HIDDEN ON)
  target_include_directories(${target} PRIVATE "${INCAL_SDK_INCLUDE_DIR}" "${INCAL_CERES_INCLUDE_DIR}")
  target_compile_features(${target} PRIVATE cxx_std_17)
  target_link_libraries(${target} PRIVATE Eigen3::Eigen)
  install(TARGETS ${target} LIBRARY DESTINATION "${INCAL_PLUGIN_SUBDIR}")
endfunction()

function(incal_add_model_plugin name)
  _incal_add_plugin(model ${name} ${ARGN})
endfunction()

function(incal_add_solver_plugin name)
  _incal_add_plugin(solver ${name} ${ARGN})
endfunction()

incal_add_model_plugin(linear21 linear21.cc)

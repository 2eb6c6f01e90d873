incal_add_model_plugin(full-matrix full_matrix.cc)

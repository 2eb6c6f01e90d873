// A deliberately broken plugin: a shared library without incal's entry symbol.
extern "C" __attribute__((visibility("default"))) int not_an_incal_plugin(void) { return 42; }

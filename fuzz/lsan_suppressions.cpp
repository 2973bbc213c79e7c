// Leaks that LeakSanitizer must not report, linked into the fuzzers and the regression test (the
// sanitizer runtime calls this function when it starts; without a sanitizer nothing does).
// assimp 5.2 (Debian 12's libassimp5) leaks a few of its own objects on some malformed OBJ files
// (fuzz/regressions/mesh_import/leak-assimp-*); the leak is inside the library, not in obscura.
extern "C" const char* __lsan_default_suppressions() { return "leak:libassimp.so\n"; }
// Keeps the "Suppressions used" table out of every test's output.
extern "C" const char* __lsan_default_options() { return "print_suppressions=0"; }

// Holder of the precompiled headers that the test executables reuse
// (tests/CMakeLists.txt): a target needs a source file to build its
// precompiled header. Nothing here is linked into a test.

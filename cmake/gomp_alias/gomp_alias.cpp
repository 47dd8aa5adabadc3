// Intentionally empty: libgomp.so.1 built from this file holds no code, only the name and the
// symbol versions that libcholmod asks of GCC's OpenMP runtime (cmake/Dependencies.cmake).

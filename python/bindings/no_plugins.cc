// The Python package's crane_plugins_static: none of the plugins' code (python/CMakeLists.txt); what links it
// links libcrane_plugins.so instead.
namespace crane::python {
int no_plugins_here = 0;  // a static library needs an object
}  // namespace crane::python

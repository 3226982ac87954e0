// Where the shipped files are (the MJCF, the estimator weights, the scenarios,
// the sweeps): `share/crane/` beside the running program's `bin/`, found at run
// time from /proc/self/exe, so that nothing compiled into the libraries names a
// folder of the machine that built them.
//   installed:   <prefix>/bin/crane     -> <prefix>/share/crane/...
//   build tree:  build/bin/crane        -> build/share/crane/..., links to the
//                source tree's mjcf/, data/, scenarios/, sweeps/ (CMakeLists.txt)
// A program elsewhere (a consumer's) passes the installed paths itself
// (find_package(crane): crane_MJCF_DIR, crane_DATA_DIR, crane_SCENARIO_DIR); a library
// loaded into another program (the Python package's bindings, whose program is python)
// names its folder with SetShareDir.
#pragma once

#include <string>
#include <string_view>

namespace crane::core {

// <the running program's folder>/../share/crane, without symbolic links when it exists.
std::string ShareDir();

// ShareDir() is `dir` from now on in this process (call it before any run starts).
void SetShareDir(std::string dir);

// ShareDir()/relative ("mjcf/crane.xml"), without symbolic links when it exists (so a
// build-tree program names the source tree's file, an installed one the install's).
std::string SharePath(std::string_view relative);

}  // namespace crane::core

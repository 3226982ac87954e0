# The installed headers: each public header of the folders DIRS (a ';'-list, relative to SRC) copied to
# OUT/crane/<folder>/..., its includes of the project's headers ("core/errors.h") written as the
# package names them ("crane/core/errors.h"), so that a consumer includes <crane/controller/...> with
# only <prefix>/include on its path and nothing lands in a generic top-level folder of /usr/local/include.
# The sources keep their own include paths (moving every #include to crane/ is a tree-wide edit).
# Usage: cmake -DSRC=DIR -DOUT=DIR -DDIRS="core|controller|..." -DROOTS="core|controller|..." -P PackageHeaders.cmake
string(REPLACE "|" ";" DIRS "${DIRS}")
file(REMOVE_RECURSE "${OUT}/crane")
foreach(dir IN LISTS DIRS)
  file(GLOB_RECURSE headers RELATIVE "${SRC}" "${SRC}/${dir}/*.h")
  foreach(h IN LISTS headers)
    file(READ "${SRC}/${h}" text)
    string(REGEX REPLACE "#include \"(${ROOTS})/" "#include \"crane/\\1/" text "${text}")
    file(WRITE "${OUT}/crane/${h}" "${text}")
  endforeach()
endforeach()
file(TOUCH "${OUT}/headers.stamp")

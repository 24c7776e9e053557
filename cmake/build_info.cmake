# Run at every build: writes the build identity (commit, dirty flag) into build_info.cpp, touching
# the file only when it changed, so provenance never names a stale commit.
execute_process(COMMAND git rev-parse --short=12 HEAD WORKING_DIRECTORY ${SRC}
                OUTPUT_VARIABLE commit OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET RESULT_VARIABLE rc)
if(NOT rc EQUAL 0 OR NOT commit)
  set(commit "unknown")
else()
  execute_process(COMMAND git status --porcelain --untracked-files=no WORKING_DIRECTORY ${SRC}
                  OUTPUT_VARIABLE dirty OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
  if(dirty)
    set(commit "${commit}-dirty")
  endif()
endif()
# The engine's identity for result caches: a hash of every engine source file, the compiler and
# the flags. A change to any of them invalidates cached runs; a change elsewhere does not.
file(GLOB_RECURSE engine_sources ${SRC}/engine/dem/*.hpp ${SRC}/engine/dem/*.cpp ${SRC}/engine/vem/*.hpp ${SRC}/engine/vem/*.cpp)
list(SORT engine_sources)
set(all "${COMPILER} ${FLAGS}")
foreach(f IN LISTS engine_sources)
  file(SHA256 ${f} h)
  string(APPEND all "${h}")
endforeach()
string(SHA256 engine_id "${all}")
string(SUBSTRING ${engine_id} 0 16 engine_id)
set(text "// Generated at build time by cmake/build_info.cmake.\n#include \"build_info.hpp\"\nnamespace vem {\nconst char* build_commit() { return \"${commit}\"; }\nconst char* build_version() { return \"${VERSION}\"; }\nconst char* build_compiler() { return \"${COMPILER}\"; }\nconst char* build_flags() { return \"${FLAGS}\"; }\nconst char* build_engine_id() { return \"${engine_id}\"; }\n}\n")
if(EXISTS ${OUT})
  file(READ ${OUT} old)
endif()
if(NOT "${old}" STREQUAL "${text}")
  file(WRITE ${OUT} "${text}")
endif()

# The dependencies of abt::pomdp_file, found the same way in abt's own build
# and for a consumer of the installed package (where this file is
# abtPomdpFileFindDependencies.cmake, included by the generated
# abtPomdpFileDependencies.cmake). The caller defines abt_find (cmake/abtInstall.cmake).

abt_find(ZLIB 1.2)
abt_find(pugixml 1.9 CONFIG)

# layers.cmake: each library shows its dependents its own folder's headers and no other folder.
#
# gyrorts_layer_headers(TARGET FOLDER): TARGET's dependents include FOLDER's headers as
# "FOLDER/...", through an include root in the build tree that holds only FOLDER (a symbolic link
# to it). A file that includes a header of a layer above its own (geo <- drivers <- service <- api
# <- app) then fails to compile: its target cannot see that folder. tests/ and bench/ see the
# whole repository; tests/repo/layering_test.cpp checks the include lines as well.
function(gyrorts_layer_headers target folder)
  set(root ${PROJECT_BINARY_DIR}/include/${folder})
  if(NOT IS_SYMLINK ${root}/${folder})
    file(MAKE_DIRECTORY ${root})
    file(CREATE_LINK ${PROJECT_SOURCE_DIR}/${folder} ${root}/${folder} SYMBOLIC)
  endif()
  target_include_directories(${target} PUBLIC ${root})
endfunction()

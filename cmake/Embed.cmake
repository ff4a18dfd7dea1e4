# jointly_embed(OUTPUT_CPP name=path ...): generates OUTPUT_CPP defining std::string_view name()
# for each file, rebuilt when a file changes.
function(jointly_embed output)
  set(depends)
  foreach(entry IN LISTS ARGN)
    string(REPLACE "=" ";" pair "${entry}")
    list(GET pair 1 path)
    list(APPEND depends "${path}")
  endforeach()
  string(REPLACE ";" "|" files "${ARGN}")  # one argument; the script splits it again
  add_custom_command(
    OUTPUT ${output}
    COMMAND ${CMAKE_COMMAND} -DOUT=${output} "-DFILES=${files}" -P ${PROJECT_SOURCE_DIR}/cmake/embed_text.cmake
    DEPENDS ${depends} ${PROJECT_SOURCE_DIR}/cmake/embed_text.cmake
    VERBATIM)
endfunction()

# vkmarch_embed_files(TARGET name OUTPUT file.cpp BASE dir FILES f1 f2 ... NAMESPACE ns)
# Generates a C++ source defining `std::span<const EmbeddedFile> ns::embeddedFiles()`, the files'
# bytes keyed by their path relative to BASE. The shaders and the default scene travel inside the
# binary, so an installed vkmarch needs no source tree.
set(VKMARCH_EMBED_SCRIPT "${CMAKE_CURRENT_LIST_DIR}/embed_files.cmake")

function(vkmarch_embed_files)
  cmake_parse_arguments(ARG "" "OUTPUT;BASE;NAMESPACE" "FILES" ${ARGN})
  add_custom_command(
    OUTPUT "${ARG_OUTPUT}"
    COMMAND ${CMAKE_COMMAND} "-DOUTPUT=${ARG_OUTPUT}" "-DBASE=${ARG_BASE}"
            "-DNAMESPACE=${ARG_NAMESPACE}" "-DFILES=${ARG_FILES}" -P "${VKMARCH_EMBED_SCRIPT}"
    DEPENDS ${ARG_FILES} "${VKMARCH_EMBED_SCRIPT}"
    COMMENT "Embedding ${ARG_NAMESPACE} files"
    VERBATIM)
endfunction()

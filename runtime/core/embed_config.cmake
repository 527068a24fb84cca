# Writes a C++ source holding every file under CONFIG_DIR as a string, so the
# `imp` binary carries its default config (cmake -P, run by the build).
file(GLOB_RECURSE files RELATIVE "${CONFIG_DIR}" "${CONFIG_DIR}/*.yaml")
list(SORT files)
set(out "// Generated from config/ by runtime/core/embed_config.cmake. Do not edit.\n")
string(APPEND out "#include \"runtime/core/embedded_files.hpp\"\n\nnamespace imp::config {\nnamespace {\n")
string(APPEND out "constexpr EmbeddedFile kFiles[] = {\n")
foreach(f IN LISTS files)
  file(READ "${CONFIG_DIR}/${f}" text)
  string(APPEND out "    {\"${f}\", R\"imp_embedded(${text})imp_embedded\"},\n")
endforeach()
string(APPEND out "};\n}  // namespace\n\nstd::span<const EmbeddedFile> embeddedConfig() { return kFiles; }\n\n}  // namespace imp::config\n")
file(WRITE "${OUTPUT}.tmp" "${out}")
file(COPY_FILE "${OUTPUT}.tmp" "${OUTPUT}" ONLY_IF_DIFFERENT)

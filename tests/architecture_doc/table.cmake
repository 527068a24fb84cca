# Reads the folder table of docs/architecture.md, the one both include_rules and
# architecture_doc read. A row is "| `<folder>/` | what it holds | may include |"; sets
#   arch_folders           every row's folder, in order (twice if it has two rows)
#   arch_cell_<folder>     its last cell, the may-include cell
#   arch_bad_rows          the folders whose row does not end with a cell
macro(imp_read_architecture_table doc)
  file(STRINGS "${doc}" _arch_rows ENCODING UTF-8 REGEX "^\\| `[^`]+/` \\|")
  set(arch_folders "")
  set(arch_bad_rows "")
  foreach(_arch_row IN LISTS _arch_rows)
    string(REGEX MATCH "^\\| `([^`]+/)` \\|" _ "${_arch_row}")
    set(_arch_folder "${CMAKE_MATCH_1}")
    list(APPEND arch_folders "${_arch_folder}")
    if(_arch_row MATCHES "\\|([^|]*)\\|[ \t]*$")
      set(arch_cell_${_arch_folder} "${CMAKE_MATCH_1}")
    else()
      list(APPEND arch_bad_rows "${_arch_folder}")
    endif()
  endforeach()
endmacro()

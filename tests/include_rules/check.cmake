# The include rules of DESIGN.md, read off the #include lines of the tree:
#   hal/               includes hal/ only
#   runtime/core/      hal/ and runtime/core/
#   drivers/<name>/    hal/, runtime/core/ and its own folder
#   sim_devices/       hal/, runtime/core/ and sim_devices/
#   runtime/<stage>/   hal/, runtime/core/, itself and the stages below it (kStageDeps)
#   runtime/app/       anything: the one composition root
# and the stage graph must be a DAG. Fails naming file, line and the include.
#   cmake -DROOT=<tree> -P check.cmake
# Quoted includes only; <...> are libraries. An include without a folder is its own folder's.

# Each stage and the stages it may include. A new stage adds its line here.
set(kStageDeps
  "vision:"
  "tracking:"
  "behavior:"
  "interaction:vision"
  "render:behavior,ibr,vhmr"
  "calibration:tracking,vision"
  "bench:tracking,vision,interaction"
  "haptics:"
  "ibr:"
  "vhmr:"
  "study:behavior,interaction"
  "pipeline:tracking,vision,interaction,behavior,render,haptics,ibr,vhmr")

cmake_minimum_required(VERSION 3.25)

if(NOT ROOT)
  message(FATAL_ERROR "include_rules: pass -DROOT=<source tree>")
endif()

foreach(entry IN LISTS kStageDeps)
  string(REPLACE ":" ";" parts "${entry}")
  list(GET parts 0 stage)
  list(LENGTH parts n)
  set(deps_${stage} "")
  if(n GREATER 1)
    list(GET parts 1 depText)
    string(REPLACE "," ";" deps_${stage} "${depText}")
  endif()
  list(APPEND stages ${stage})
endforeach()

# The stage graph is a DAG: repeatedly remove stages whose deps are all removed.
set(remaining ${stages})
set(done "")
while(remaining)
  set(progress FALSE)
  foreach(s IN LISTS remaining)
    set(ready TRUE)
    foreach(d IN LISTS deps_${s})
      if(NOT d IN_LIST done)
        set(ready FALSE)
      endif()
    endforeach()
    if(ready)
      list(APPEND done ${s})
      list(REMOVE_ITEM remaining ${s})
      set(progress TRUE)
    endif()
  endforeach()
  if(NOT progress)
    message(FATAL_ERROR "include_rules: the stage graph has a cycle among: ${remaining}")
  endif()
endwhile()

# "hal", "core", "app", "stage:<name>", "driver:<name>", "sim" or "" (not ruled).
function(module_of path out)
  set(m "")
  if(path MATCHES "^hal/")
    set(m "hal")
  elseif(path MATCHES "^runtime/core/")
    set(m "core")
  elseif(path MATCHES "^runtime/app/")
    set(m "app")
  elseif(path MATCHES "^runtime/([^/]+)/")
    set(m "stage:${CMAKE_MATCH_1}")
  elseif(path MATCHES "^drivers/([^/]+)/")
    set(m "driver:${CMAKE_MATCH_1}")
  elseif(path MATCHES "^sim_devices/")
    set(m "sim")
  endif()
  set(${out} "${m}" PARENT_SCOPE)
endfunction()

function(allowed from to out)
  set(ok FALSE)
  if(to STREQUAL from OR from STREQUAL "app" OR to STREQUAL "hal")
    set(ok TRUE)
  elseif(to STREQUAL "core" AND NOT from STREQUAL "hal")
    set(ok TRUE)
  elseif(from MATCHES "^stage:(.+)$" AND to MATCHES "^stage:(.+)$")
    string(REGEX REPLACE "^stage:" "" a "${from}")
    string(REGEX REPLACE "^stage:" "" b "${to}")
    if(b IN_LIST deps_${a})
      set(ok TRUE)
    endif()
  endif()
  set(${out} ${ok} PARENT_SCOPE)
endfunction()

function(rule_text from out)
  if(from STREQUAL "hal")
    set(t "hal/ includes hal/ only")
  elseif(from STREQUAL "core")
    set(t "runtime/core/ includes hal/ and runtime/core/ only")
  elseif(from MATCHES "^driver:(.+)$")
    set(t "drivers/${CMAKE_MATCH_1}/ includes hal/, runtime/core/ and its own folder only")
  elseif(from STREQUAL "sim")
    set(t "sim_devices/ includes hal/, runtime/core/ and sim_devices/ only")
  else()
    string(REGEX REPLACE "^stage:" "" s "${from}")
    string(REPLACE ";" ", " d "${deps_${s}}")
    if(NOT s IN_LIST stages)
      set(t "runtime/${s}/ is not a declared stage: add it to kStageDeps in tests/include_rules/check.cmake")
    elseif(d STREQUAL "")
      set(t "runtime/${s}/ includes hal/, runtime/core/ and itself only")
    else()
      set(t "runtime/${s}/ includes hal/, runtime/core/, itself and the stages ${d} only")
    endif()
  endif()
  set(${out} "${t}" PARENT_SCOPE)
endfunction()

file(GLOB_RECURSE sources RELATIVE ${ROOT} ${ROOT}/hal/* ${ROOT}/runtime/* ${ROOT}/drivers/* ${ROOT}/sim_devices/*)
list(FILTER sources INCLUDE REGEX "\\.(c|cc|cpp|h|hpp)$")
set(violations 0)
set(checked 0)
foreach(file IN LISTS sources)
  module_of(${file} from)
  if(from STREQUAL "" OR from STREQUAL "app")
    continue()
  endif()
  file(STRINGS ${ROOT}/${file} lines)
  set(lineNo 0)
  foreach(line IN LISTS lines)
    math(EXPR lineNo "${lineNo} + 1")
    if(NOT line MATCHES "^[ \t]*#[ \t]*include[ \t]+\"([^\"]+)\"")
      continue()
    endif()
    set(target "${CMAKE_MATCH_1}")
    math(EXPR checked "${checked} + 1")
    if(NOT target MATCHES "/")
      continue()  # a file of its own folder
    endif()
    module_of(${target} to)
    if(to STREQUAL "")
      continue()  # a generated or third-party header
    endif()
    allowed(${from} ${to} ok)
    if(NOT ok)
      rule_text(${from} why)
      message("${file}:${lineNo}: #include \"${target}\": ${why}")
      math(EXPR violations "${violations} + 1")
    endif()
  endforeach()
endforeach()
if(violations GREATER 0)
  message(FATAL_ERROR "include_rules: ${violations} include(s) against the layering (DESIGN.md, Layout)")
endif()
message("include_rules: ${checked} includes checked, the stage graph is a DAG: ${done}")

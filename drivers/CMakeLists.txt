# Real backends, one folder each; each is the only code that includes and links its
# library. Every driver is behind IMP_DRIVER_<NAME>, ON by default when its library
# is found. The composition root (runtime/app) links the enabled ones and gets
# IMP_HAVE_DRIVER_<NAME> to register them.
set(IMP_ENABLED_DRIVERS "" CACHE INTERNAL "drivers built into imp")

# imp_driver(NAME FOUND_VAR): declares the option and adds the folder when it is ON.
function(imp_driver name found)
  string(TOUPPER ${name} upper)
  option(IMP_DRIVER_${upper} "Build the ${name} driver" ${${found}})
  if(IMP_DRIVER_${upper})
    if(NOT ${found})
      message(FATAL_ERROR "IMP_DRIVER_${upper}=ON but its library was not found")
    endif()
    add_subdirectory(${name})
    set(IMP_ENABLED_DRIVERS ${IMP_ENABLED_DRIVERS} ${name} CACHE INTERNAL "drivers built into imp")
    message(STATUS "imp: driver ${name} ON")
  else()
    message(STATUS "imp: driver ${name} OFF")
  endif()
endfunction()

# file: composited frames as PNG files (OpenCV imgcodecs, a hard dependency anyway).
set(IMP_HAVE_IMGCODECS ${OpenCV_FOUND})
imp_driver(file IMP_HAVE_IMGCODECS)

# Behaviour models written in C against ../fmi2.h, each packaged at build time into
# ${PROJECT_BINARY_DIR}/fmus/<id>.fmu (= IMP_FMU_OUTPUT_DIR): a zip of modelDescription.xml + binaries/linux64/<id>.so.
add_custom_target(imp_fmus ALL)

# imp_fmu(id SOURCES ... DESCRIPTION xml [RESOURCES file...] [TEST_ONLY]): RESOURCES land in the
# FMU's resources/ folder; TEST_ONLY models are neither installed nor part of the default FMU set.
function(imp_fmu id)
  cmake_parse_arguments(F "TEST_ONLY" "DESCRIPTION" "SOURCES;RESOURCES" ${ARGN})
  add_library(${id} MODULE ${F_SOURCES} ${CMAKE_CURRENT_FUNCTION_LIST_DIR}/common/fmi2_model.c)
  # Never a unity build: fmi2_model.c defines FMI2_DECLARE_EXPORTS before it includes fmi2.h;
  # in one unity file the model's include of fmi2.h came first and no fmi2* was exported.
  set_target_properties(${id} PROPERTIES PREFIX "" OUTPUT_NAME ${id} C_VISIBILITY_PRESET hidden
                        LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/${id}_lib UNITY_BUILD OFF)
  target_include_directories(${id} PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_libraries(${id} PRIVATE m)
  set(stage ${CMAKE_CURRENT_BINARY_DIR}/${id}_fmu)
  set(fmu ${PROJECT_BINARY_DIR}/fmus/${id}.fmu)
  set(members modelDescription.xml binaries)
  set(copy_resources "")
  if(F_RESOURCES)
    list(APPEND members resources)
    set(copy_resources COMMAND ${CMAKE_COMMAND} -E make_directory ${stage}/resources
                       COMMAND ${CMAKE_COMMAND} -E copy ${F_RESOURCES} ${stage}/resources/)
  endif()
  add_custom_command(
    OUTPUT ${fmu}
    COMMAND ${CMAKE_COMMAND} -E rm -rf ${stage}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${stage}/binaries/linux64 ${PROJECT_BINARY_DIR}/fmus
    COMMAND ${CMAKE_COMMAND} -E copy ${F_DESCRIPTION} ${stage}/modelDescription.xml
    COMMAND ${CMAKE_COMMAND} -E copy $<TARGET_FILE:${id}> ${stage}/binaries/linux64/${id}.so
    ${copy_resources}
    COMMAND ${CMAKE_COMMAND} -E chdir ${stage} ${CMAKE_COMMAND} -E tar cf ${fmu} --format=zip ${members}
    DEPENDS ${id} ${F_DESCRIPTION} ${F_RESOURCES}
    COMMENT "Packaging ${id}.fmu")
  add_custom_target(${id}_fmu ALL DEPENDS ${fmu})
  if(NOT F_TEST_ONLY)
    add_dependencies(imp_fmus ${id}_fmu)
    install(FILES ${fmu} DESTINATION share/imp/fmus)
  endif()
endfunction()

imp_fmu(hot_mixer SOURCES hot_mixer/hot_mixer.c DESCRIPTION ${CMAKE_CURRENT_SOURCE_DIR}/hot_mixer/modelDescription.xml)
imp_fmu(oven SOURCES oven/oven.c DESCRIPTION ${CMAKE_CURRENT_SOURCE_DIR}/oven/modelDescription.xml)

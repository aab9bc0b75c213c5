# End-to-end tests of the graphbuild command line, with the exact error text it must print.
set(data ${MOTION_DATA_DIR})
set(work ${CMAKE_CURRENT_BINARY_DIR}/work)
file(MAKE_DIRECTORY ${work})
file(WRITE ${work}/truncated.bvh "HIERARCHY\nROOT Hips\n{\n  OFFSET 0 0 0\n")
file(WRITE ${work}/bad_frame.bvh
  "HIERARCHY\nROOT Hips\n{\n OFFSET 0 0 0\n CHANNELS 3 Xposition Yposition Zposition\n End Site\n {\n  OFFSET 0 1 0\n }\n}\n"
  "MOTION\nFrames: 2\nFrame Time: 0.1\n0 0 0\n0 0\n")

# cli_test(NAME EXIT code ARGS args... [STDERR text] [STDOUT regex] [NO_FILE path] [FILE path regex])
function(cli_test name)
  cmake_parse_arguments(T "" "EXIT;STDERR;STDOUT;NO_FILE" "ARGS;FILE" ${ARGN})
  set(defs -DEXPECT_EXIT=${T_EXIT})
  if(DEFINED T_STDERR)
    list(APPEND defs "-DEXPECT_STDERR=${T_STDERR}")
  endif()
  if(DEFINED T_STDOUT)
    list(APPEND defs "-DSTDOUT_MATCHES=${T_STDOUT}")
  endif()
  if(DEFINED T_NO_FILE)
    list(APPEND defs "-DNO_FILE=${T_NO_FILE}")
  endif()
  if(DEFINED T_FILE)
    string(REPLACE ";" "^^" file_arg "${T_FILE}")
    list(APPEND defs "-DFILE_MATCHES=${file_arg}")
  endif()
  # Lists travel to the script joined by ^^, since ctest would split them at ';'.
  string(REPLACE ";" "^^" command "$<TARGET_FILE:graphbuild>;${T_ARGS}")
  add_test(NAME cli.${name} COMMAND ${CMAKE_COMMAND} "-DCOMMAND=${command}" ${defs}
           -P ${CMAKE_CURRENT_SOURCE_DIR}/check_cli.cmake)
endfunction()

set(bandai ${data}/walk_styles/bandai_namco_1/dataset-1_walk_active_001.bvh)

cli_test(info_text EXIT 0 ARGS info ${bandai} STDOUT "joints       22\n  end sites    5\n.*pelvis       Hips")
cli_test(info_json EXIT 0 ARGS info --json ${bandai} ${data}/cmu/131_01.bvh
         STDOUT "\"joints\": 22,\n    \"end_sites\": 5,.*\"frames\": 146,.*\"joints\": 31,.*\"frames\": 994")
cli_test(info_truncated EXIT 1 ARGS info ${bandai} ${work}/truncated.bvh
         STDERR "graphbuild: error: ${work}/truncated.bvh:5:1: expected CHANNELS, found end of file")
cli_test(info_missing_file EXIT 1 ARGS info ${work}/missing.bvh
         STDERR "graphbuild: error: ${work}/missing.bvh: cannot open file")
cli_test(info_help EXIT 0 ARGS info --help STDOUT "--json")
cli_test(no_subcommand EXIT 106 ARGS)
cli_test(fk_json EXIT 0 ARGS fk ${bandai} --start 10 --end 16 --stride 3
         STDOUT "^\\{\"joints\":\\[\"joint_Root\",\"Hips\",.*\"Toes_R_EndSite\"\\],\"parents\":\\[-1,0,1,.*\"frame_indices\":\\[10,13\\],\"frames\":\\[\\[\\[")
cli_test(fk_out EXIT 0 ARGS fk ${bandai} --end 2 --out ${work}/fk.json FILE ${work}/fk.json "\"frame_indices\":\\[0,1\\]")
cli_test(fk_bad_frame EXIT 1 ARGS fk ${work}/bad_frame.bvh --out ${work}/fk_bad.json NO_FILE ${work}/fk_bad.json
         STDERR "graphbuild: error: ${work}/bad_frame.bvh:15:1: frame 1 has 2 values, expected 3")
cli_test(fk_bad_stride EXIT 105 ARGS fk ${bandai} --stride 0)

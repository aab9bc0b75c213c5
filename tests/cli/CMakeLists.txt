# End-to-end tests of the graphbuild command line, with the exact error text it must print.
set(data ${MOTION_DATA_DIR})
set(work ${CMAKE_CURRENT_BINARY_DIR}/work)
file(MAKE_DIRECTORY ${work})
file(WRITE ${work}/truncated.bvh "HIERARCHY\nROOT Hips\n{\n  OFFSET 0 0 0\n")
file(WRITE ${work}/bad_frame.bvh
  "HIERARCHY\nROOT Hips\n{\n OFFSET 0 0 0\n CHANNELS 3 Xposition Yposition Zposition\n End Site\n {\n  OFFSET 0 1 0\n }\n}\n"
  "MOTION\nFrames: 2\nFrame Time: 0.1\n0 0 0\n0 0\n")

# cli_test(NAME EXIT code ARGS args... [STDERR text] [STDERR_MATCHES regex] [STDOUT regex] [NO_FILE path]
#          [FILE path regex] [NEEDS fixtures])
function(cli_test name)
  cmake_parse_arguments(PARSE_ARGV 1 T "" "EXIT;STDERR;STDERR_MATCHES;STDOUT;NO_FILE;NEEDS" "ARGS;FILE")
  set(defs -DEXPECT_EXIT=${T_EXIT})
  if(DEFINED T_STDERR)
    string(REPLACE ";" "^^" stderr_arg "${T_STDERR}")
    list(APPEND defs "-DEXPECT_STDERR=${stderr_arg}")
  endif()
  if(DEFINED T_STDERR_MATCHES)
    list(APPEND defs "-DSTDERR_MATCHES=${T_STDERR_MATCHES}")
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
  if(DEFINED T_NEEDS)
    set_tests_properties(cli.${name} PROPERTIES FIXTURES_REQUIRED "${T_NEEDS}")
  endif()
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
cli_test(no_subcommand EXIT 2 ARGS STDERR "graphbuild: error: A subcommand is required\n(graphbuild --help, or graphbuild COMMAND --help)")
cli_test(mistyped_subcommand EXIT 2 ARGS --max-frames 5000 biuld clips STDERR_MATCHES "^graphbuild: error: unknown command 'biuld'\; the commands are info, fk, .*, build, .*view\n")
cli_test(fk_json EXIT 0 ARGS fk ${bandai} --start 10 --end 16 --stride 3
         STDOUT "^\\{\"joints\":\\[\"joint_Root\",\"Hips\",.*\"Toes_R_EndSite\"\\],\"parents\":\\[-1,0,1,.*\"frame_indices\":\\[10,13\\],\"frames\":\\[\\[\\[")
cli_test(fk_out EXIT 0 ARGS fk ${bandai} --end 2 --out ${work}/fk.json FILE ${work}/fk.json "\"frame_indices\":\\[0,1\\]")
cli_test(fk_bad_frame EXIT 1 ARGS fk ${work}/bad_frame.bvh --out ${work}/fk_bad.json NO_FILE ${work}/fk_bad.json
         STDERR "graphbuild: error: ${work}/bad_frame.bvh:15:1: frame 1 has 2 values, expected 3")
cli_test(fk_bad_stride EXIT 2 ARGS fk ${bandai} --stride 0 STDERR_MATCHES "^graphbuild: error: --stride: must be in \\[1, 1000000000\\], got 0\n")

cli_test(export_gltf EXIT 0 ARGS export ${bandai} --out ${work}/walk.gltf
         FILE ${work}/walk.gltf "\"version\": \"2.0\".*\"name\": \"Hips\"")
cli_test(export_not_gltf EXIT 2 ARGS export ${bandai} --out ${work}/export_named.bvh NO_FILE ${work}/export_named.bvh
         STDERR_MATCHES "^graphbuild: error: --out: expected a name ending in .glb or .gltf")
cli_test(export_bad_unit EXIT 2 ARGS export ${bandai} --out ${work}/never.glb --metres-per-unit 0 NO_FILE ${work}/never.glb
         STDERR_MATCHES "^graphbuild: error: --metres-per-unit: must be in .0, 1e.06., got 0")
cli_test(export_bad_frame EXIT 1 ARGS export ${work}/bad_frame.bvh --out ${work}/bad.glb NO_FILE ${work}/bad.glb
         STDERR "graphbuild: error: ${work}/bad_frame.bvh:15:1: frame 1 has 2 values, expected 3")
cli_test(fk_huge_stride EXIT 0 ARGS fk ${bandai} --stride 1000000000 --out ${work}/fk_one.json FILE ${work}/fk_one.json "\"frame_indices\":\\[0\\]")
cli_test(fk_end_before_start EXIT 2 ARGS fk ${bandai} --start 10 --end 5
         STDERR "graphbuild: error: --end: must not be before --start (10)\n(graphbuild --help, or graphbuild COMMAND --help)")
cli_test(fk_start_past_the_end EXIT 1 ARGS fk ${bandai} --start 100000
         STDERR "graphbuild: error: ${bandai}: has 146 frames; --start 100000 is past them")
cli_test(fk_out_is_the_input EXIT 1 ARGS fk ${bandai} --out ${bandai}
         STDERR "graphbuild: error: ${bandai}: is also an input of this run; it would be overwritten")
cli_test(version EXIT 0 ARGS --version STDOUT "^graphbuild [0-9]+\\.[0-9]+\\.[0-9]+")

file(WRITE ${work}/bad_field.json "{\"fps\": 30, \"terms\": {\"angles\": {\"coefficient\": 1, \"wieghts\": {}}}}")
file(WRITE ${work}/bad_joint.json "{\"terms\": {\"angles\": {\"weights\": {\"Hed\": 1}}}}")
file(WRITE ${work}/sigmoid.json "{\"measure\": {\"kind\": \"sigmoid\", \"s\": 10, \"c\": 0.2}}")
set(bandai2 ${data}/walk_styles/bandai_namco_1/dataset-1_walk_active_002.bvh)

cli_test(matrix_csv EXIT 0 ARGS matrix ${bandai} ${bandai2} --metric ${work}/sigmoid.json --csv ${work}/m.csv
         FILE ${work}/m.csv "^[0-9.e+-]+(,[0-9.e+-]+)*\n")
cli_test(matrix_stdout EXIT 0 ARGS matrix ${data}/walk_styles/bandai_namco_1/dataset-1_walk_normal_002.bvh
         STDOUT "^0,0\\.[0-9]+,[0-9.e+-,]+\n[0-9.e+-]+,0,")
cli_test(matrix_png EXIT 0 ARGS matrix ${bandai} --png ${work}/m.png --threads 1 FILE ${work}/m.png "^.PNG")
cli_test(matrix_bad_field EXIT 1 ARGS matrix ${bandai} --metric ${work}/bad_field.json --csv ${work}/never.csv
         NO_FILE ${work}/never.csv
         STDERR "graphbuild: error: ${work}/bad_field.json:1:63: terms.angles.wieghts: unknown field; expected one of coefficient, weights, measure")
cli_test(matrix_bad_joint EXIT 1 ARGS matrix ${bandai} --metric ${work}/bad_joint.json --png ${work}/never.png
         NO_FILE ${work}/never.png
         STDERR "graphbuild: error: ${work}/bad_joint.json: terms.angles.weights.Hed: unknown joint 'Hed' in this skeleton")
cli_test(matrix_skeletons EXIT 1 ARGS matrix ${bandai} ${data}/cmu/131_01.bvh
         STDERR "graphbuild: error: 131_01: its skeleton differs from dataset-1_walk_active_001's; clips of different skeletons cannot be compared")
cli_test(matrix_unwritable EXIT 1 ARGS matrix ${bandai} --csv ${work}/no/such/dir/m.csv
         STDERR "graphbuild: error: ${work}/no/such/dir/m.csv: cannot be written: the folder ${work}/no/such/dir does not exist")

# The graph builder on the project's own demo walks.
find_package(Python3 REQUIRED COMPONENTS Interpreter)
add_test(NAME cli.make_demo_walks COMMAND make_walks ${work}/demo --seconds 4)
set_tests_properties(cli.make_demo_walks PROPERTIES FIXTURES_SETUP demo_walks)
cli_test(build_demo EXIT 0 NEEDS demo_walks ARGS build ${work}/demo --out ${work}/graph.json --dot ${work}/graph.dot --threads 2
         --heatmaps ${work}/heatmaps FILE ${work}/graph.dot "^digraph motion_graph")
set_tests_properties(cli.build_demo PROPERTIES FIXTURES_SETUP demo_graph)
cli_test(build_svg_heatmaps EXIT 0 NEEDS demo_walks ARGS build ${work}/demo --out ${work}/graph_svg.json --quiet
         --heatmaps ${work}/svg_maps --heatmap-format svg
         FILE ${work}/svg_maps/000_001_walk_brisk__walk_normal.svg "^<\\?xml.*<svg")
cli_test(build_heatmap_format EXIT 2 NEEDS demo_walks ARGS build ${work}/demo --out ${work}/never_graph.json
         --heatmaps ${work}/never_maps --heatmap-format jpg NO_FILE ${work}/never_graph.json
         STDERR_MATCHES "^graphbuild: error: --heatmap-format: jpg not in \\{png,svg\\}")
cli_test(build_demo_one_thread EXIT 0 NEEDS demo_walks ARGS build ${work}/demo --out ${work}/graph_1.json --threads 1 --quiet
         STDERR "")
set_tests_properties(cli.build_demo_one_thread PROPERTIES FIXTURES_SETUP demo_graph)
add_test(NAME cli.build_same_bytes_any_threads COMMAND ${CMAKE_COMMAND} -E compare_files ${work}/graph.json ${work}/graph_1.json)
set_tests_properties(cli.build_same_bytes_any_threads PROPERTIES FIXTURES_REQUIRED demo_graph)
add_test(NAME cli.graph_json_matches_schema
         COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/validate_json.py ${PROJECT_SOURCE_DIR}/docs/graph.schema.json
                 ${work}/graph.json)
set_tests_properties(cli.graph_json_matches_schema PROPERTIES FIXTURES_REQUIRED demo_graph)
# The validator itself must reject what breaks the schema.
file(WRITE ${work}/not_a_graph.json "{\"format\": \"motiongraph-graph/1\", \"nodes\": [{\"id\": -1}]}")
add_test(NAME cli.schema_rejects_a_bad_graph
         COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/validate_json.py ${PROJECT_SOURCE_DIR}/docs/graph.schema.json
                 ${work}/not_a_graph.json)
# The validator's own words, so that a validator that cannot run does not pass.
set_tests_properties(cli.schema_rejects_a_bad_graph PROPERTIES PASS_REGULAR_EXPRESSION "not_a_graph\\.json: nodes/0/id: -1 is less than the minimum of 0")
cli_test(synth_demo EXIT 0 NEEDS demo_graph ARGS synth ${work}/graph.json --seconds 5 --seed 4 --out ${work}/walk.bvh)
set_tests_properties(cli.synth_demo PROPERTIES FIXTURES_SETUP demo_walk)
cli_test(synth_reads_back EXIT 0 NEEDS demo_walk ARGS info --json ${work}/walk.bvh STDOUT "\"frames\": 150,")
cli_test(synth_bad_graph EXIT 1 ARGS synth ${work}/not_a_graph.json --seconds 1 --out ${work}/never.bvh NO_FILE ${work}/never.bvh
         STDERR "graphbuild: error: ${work}/not_a_graph.json:1:1: metric: missing")
cli_test(build_mixed_skeletons EXIT 1 ARGS build ${bandai} ${data}/cmu/131_01.bvh --out ${work}/never.json NO_FILE ${work}/never.json
         STDERR "graphbuild: error: ${data}/cmu/131_01.bvh: its skeleton differs from ${bandai}'s; a motion graph needs clips of one skeleton")
# Coverage: without bridges the brisk and slow walks are islands of their own.
cli_test(build_names_lost_clips EXIT 0 NEEDS demo_walks ARGS build ${work}/demo --no-bridges --out ${work}/islands.json
         STDERR_MATCHES "coverage: 3 of 5 clips \\(60.0 %\\).*\ngraphbuild: warning: clips lost from the graph: walk_brisk, walk_slow\n$")
cli_test(build_min_coverage EXIT 1 NEEDS demo_walks ARGS build ${work}/demo --no-bridges --min-coverage 90 --quiet
         --out ${work}/never.json NO_FILE ${work}/never.json
         STDERR_MATCHES "^graphbuild: error: the graph keeps 3 of 5 clips \\(60 %\\) and [0-9.]+ % of the frames, below the minimum coverage 90 %; lost: walk_brisk, walk_slow\n$")
cli_test(build_empty_graph EXIT 1 ARGS build ${bandai} --threshold 1e-6 --quiet --out ${work}/never.json NO_FILE ${work}/never.json
         STDERR "graphbuild: error: no transitions: no cycle of transitions joins the clips, so the graph would be empty (the largest pair threshold was 1e-06; raise it, or give clips that come closer to each other)")
cli_test(build_bad_spacing EXIT 2 NEEDS demo_walks ARGS build ${work}/demo --spacing -1 --out ${work}/never.json NO_FILE ${work}/never.json
         STDERR "graphbuild: error: --spacing: must be in [0, 60], got -1")
cli_test(build_bad_bridge_blend EXIT 2 NEEDS demo_walks ARGS build ${work}/demo --bridge-blend-seconds 0.1 --out ${work}/never.json
         STDERR "graphbuild: error: --bridge-blend-seconds: must be in [blend_seconds = 0.3, 10], got 0.1")
# A longer blend alone takes the bridges' longest blend with it.
cli_test(build_long_blend EXIT 0 NEEDS demo_walks ARGS build ${work}/demo --blend-seconds 0.9 --quiet --out ${work}/long_blend.json
         FILE ${work}/long_blend.json "\"blend_seconds\":0.9,.*\"bridge_blend_seconds\":0.9,")
cli_test(inspect_text EXIT 0 NEEDS demo_graph ARGS inspect ${work}/graph.json
         STDOUT "components +1 strongly connected, 0 dead ends\ncoverage +5 of 5 clips .*walk_turn_right")
cli_test(inspect_json EXIT 0 NEEDS demo_graph ARGS inspect ${work}/graph.json --json
         STDOUT "\"components\": 1,\n  \"dead_ends\": 0,.*\"clip_edge_frames\": {")
cli_test(inspect_bad_graph EXIT 1 ARGS inspect ${work}/not_a_graph.json
         STDERR "graphbuild: error: ${work}/not_a_graph.json:1:1: metric: missing")
file(MAKE_DIRECTORY ${work}/empty)
cli_test(build_empty_folder EXIT 1 ARGS build ${work}/empty STDERR "graphbuild: error: ${work}/empty: no .bvh files in this folder")
cli_test(build_missing_file EXIT 1 ARGS build ${work}/missing.bvh STDERR "graphbuild: error: ${work}/missing.bvh: cannot open file")

# Periods, whole-clip comparison, experiments and fitting, on the demo walks (walk_normal: a
# 1.0 s gait cycle, 30 frames at 30 fps).
set(demo ${work}/demo)
cli_test(period_json EXIT 0 NEEDS demo_walks ARGS period ${demo}/walk_normal.bvh --json --loop-out ${work}/loop.bvh
         STDOUT "\"period_frames\": 30,\n  \"period_seconds\": 1\\.0[0-9]*,\n  \"start_frame\": [0-9]+," FILE ${work}/loop.bvh "Frames: 30\n")
cli_test(period_too_short EXIT 1 ARGS period ${data}/walk_styles/bandai_namco_1/dataset-1_walk_normal_002.bvh
         STDERR "graphbuild: error: dataset-1_walk_normal_002: no period: the self-comparison has no minimum between the shifts looked for")
cli_test(compare_json EXIT 0 NEEDS demo_walks ARGS compare ${demo}/walk_normal.bvh ${demo}/walk_brisk.bvh --json --png ${work}/compare.png
         STDOUT "\"distance\": [0-9.e+-]+,.*\"period_b\": {.*\"curve\": " FILE ${work}/compare.png "^.PNG")
cli_test(distances_png EXIT 0 NEEDS demo_walks ARGS distances ${demo}/walk_normal.bvh ${demo}/walk_brisk.bvh
         --png ${work}/distances.png --svg ${work}/distances.svg FILE ${work}/distances.png "^.PNG")
cli_test(compare_svg EXIT 0 NEEDS demo_walks ARGS compare ${demo}/walk_normal.bvh ${demo}/walk_brisk.bvh
         --svg ${work}/compare.svg FILE ${work}/compare.svg "^<\\?xml.*<svg")
cli_test(view_log_needs_graph EXIT 2 NEEDS demo_walks ARGS view ${demo}/walk_normal.bvh --log ${work}/walk.log.json
         --out ${work}/never_view STDERR_MATCHES "^graphbuild: error: --log requires --graph")
cli_test(view_not_three EXIT 1 NEEDS demo_walks ARGS view ${demo}/walk_normal.bvh --three ${bandai} --out ${work}/never_view
         STDERR "graphbuild: error: ${bandai}: is not three.js (no THREE in it)" NO_FILE ${work}/never_view)
cli_test(view_bad_fps EXIT 2 NEEDS demo_walks ARGS view ${demo}/walk_normal.bvh --fps nan --out ${work}/never_view
         STDERR "graphbuild: error: --fps: must be in [1, 240], got nan\n(graphbuild --help, or graphbuild COMMAND --help)" NO_FILE ${work}/never_view)
cli_test(view_page EXIT 0 NEEDS demo_walks ARGS view ${demo}/walk_normal.bvh ${demo}/walk_brisk.bvh --out ${work}/view
         STDERR_MATCHES "^viewer written: open .*/view/index.html in a browser \\(2 motions\\)"
         FILE ${work}/view/motions.js "^window.VIEWER = \\{\"fps\":30.0,\"motions\":\\[\\{\"name\":\"walk_normal\"")
cli_test(matrix_svg EXIT 0 ARGS matrix ${bandai} --svg ${work}/m.svg --threads 1 FILE ${work}/m.svg "^<\\?xml.*<svg")
cli_test(distances_json EXIT 0 NEEDS demo_walks ARGS distances ${demo}/walk_normal.bvh ${demo}/walk_brisk.bvh ${demo}/walk_slow.bvh --json
         STDOUT "^\\{\"clips\":\\[\"walk_normal\",\"walk_brisk\",\"walk_slow\"\\],\"distances\":\\[\\[0\\.0,")
cli_test(design EXIT 0 NEEDS demo_walks ARGS design --clips ${demo}/walk_normal.bvh ${demo}/walk_brisk.bvh ${demo}/walk_slow.bvh
         ${demo}/walk_turn_left.bvh ${demo}/walk_turn_right.bvh --trials 60 --seed 3 --out ${work}/plan.json FILE ${work}/plan.json "\"shown\"")
set_tests_properties(cli.design PROPERTIES FIXTURES_SETUP demo_plan)
cli_test(simulate EXIT 0 NEEDS demo_plan ARGS simulate --metric ${work}/sigmoid.json --plan ${work}/plan.json --clips ${demo}/walk_normal.bvh
         ${demo}/walk_brisk.bvh ${demo}/walk_slow.bvh ${demo}/walk_turn_left.bvh ${demo}/walk_turn_right.bvh --noise 0.01
         --out ${work}/votes.json FILE ${work}/votes.json "\"chosen\"")
set_tests_properties(cli.simulate PROPERTIES FIXTURES_SETUP demo_votes)
cli_test(table_json EXIT 0 NEEDS demo_votes ARGS table ${work}/votes.json --json
         STDOUT "\"distances\":\\[\\[0\\.0,.*\"shown\":\\[\\[0\\.0,[1-9]")
cli_test(fit EXIT 0 NEEDS demo_votes ARGS fit --clips ${demo}/walk_normal.bvh ${demo}/walk_brisk.bvh ${demo}/walk_slow.bvh
         ${demo}/walk_turn_left.bvh ${demo}/walk_turn_right.bvh --votes ${work}/votes.json --measure abs --starts 4 --folds 0
         --out ${work}/fitted.json --report ${work}/report.json FILE ${work}/report.json "\"near_zero\"")
set_tests_properties(cli.fit PROPERTIES FIXTURES_SETUP demo_fit)
cli_test(fit_table_rounds EXIT 0 NEEDS demo_votes ARGS fit --clips ${demo}/walk_normal.bvh ${demo}/walk_brisk.bvh ${demo}/walk_slow.bvh
         ${demo}/walk_turn_left.bvh ${demo}/walk_turn_right.bvh --votes ${work}/votes.json --measure abs --starts 4 --folds 2
         --objective table --rounds 2 --out ${work}/fitted_table.json --report ${work}/report_table.json
         FILE ${work}/report_table.json "\"objective\": \"table\",.*\"cv_log_likelihood\": -[0-9.e+-]+,.*\"rounds\": \\[\n *\\{\n *\"loss\": [0-9.e+-]+,.*\\},\n *\\{")
cli_test(fit_bad_objective EXIT 2 NEEDS demo_votes ARGS fit --clips ${demo}/walk_normal.bvh --votes ${work}/votes.json
         --objective likelihood --out ${work}/never.json NO_FILE ${work}/never.json STDERR_MATCHES "^graphbuild: error: --objective: likelihood not in")
cli_test(fit_zero_rounds EXIT 2 NEEDS demo_votes ARGS fit --clips ${demo}/walk_normal.bvh --votes ${work}/votes.json
         --rounds 0 --out ${work}/never.json NO_FILE ${work}/never.json STDERR_MATCHES "^graphbuild: error: --rounds: must be in \\[1, 20\\], got 0\n")
set(demo_walks_5 ${demo}/walk_normal.bvh ${demo}/walk_brisk.bvh ${demo}/walk_slow.bvh ${demo}/walk_turn_left.bvh ${demo}/walk_turn_right.bvh)
cli_test(experiment_page EXIT 0 NEEDS demo_plan ARGS experiment --plan ${work}/plan.json --clips ${demo_walks_5}
         --out ${work}/page FILE ${work}/page/motions.js "^window\\.EXPERIMENT = \\{\"id\":\"[0-9a-f]+\",\"break_every\":20,")
cli_test(experiment_votes_not_plan EXIT 1 NEEDS demo_votes ARGS experiment --plan ${work}/votes.json --clips ${demo_walks_5}
         --out ${work}/never_page NO_FILE ${work}/never_page/index.html
         STDERR "graphbuild: error: ${work}/votes.json: trials[0].chosen: a plan has no choices yet; this is a votes file (give the plan from graphbuild design)")
cli_test(experiment_no_three EXIT 1 NEEDS demo_plan ARGS experiment --plan ${work}/plan.json --clips ${demo_walks_5}
         --three ${work}/no_three.js --out ${work}/never_page2 NO_FILE ${work}/never_page2/index.html
         STDERR "graphbuild: error: ${work}/no_three.js: cannot open file")
cli_test(experiment_not_three EXIT 1 NEEDS demo_plan ARGS experiment --plan ${work}/plan.json --clips ${demo_walks_5}
         --three ${work}/plan.json --out ${work}/never_page3 NO_FILE ${work}/never_page3/index.html
         STDERR "graphbuild: error: ${work}/plan.json: is not three.js (no THREE in it)")
cli_test(experiment_out_not_a_folder EXIT 1 NEEDS demo_plan ARGS experiment --plan ${work}/plan.json --clips ${demo_walks_5}
         --out /dev/null STDERR "graphbuild: error: /dev/null: cannot be made a folder for the page (Not a directory)")
cli_test(experiment_bad_break EXIT 2 NEEDS demo_plan ARGS experiment --plan ${work}/plan.json --clips ${demo_walks_5}
         --break-every -1 --out ${work}/never_page4 STDERR_MATCHES "^graphbuild: error: --break-every: must be in \\[0, 100000\\], got -1\n")
cli_test(fitted_metric_scores EXIT 0 NEEDS demo_fit ARGS matrix ${demo}/walk_normal.bvh --metric ${work}/fitted.json --csv ${work}/fitted.csv
         FILE ${work}/fitted.csv "^[0-9.e+-]+,[0-9.e+-]+,")
file(WRITE ${work}/bad_votes.json "{\"clips\": [\"a\", \"b\", \"c\", \"d\"], \"trials\": [{\"shown\": [\"a\", \"b\", \"c\", \"d\"], \"chosen\": [\"a\", \"x\"]}]}")
cli_test(table_bad_votes EXIT 1 ARGS table ${work}/bad_votes.json --csv ${work}/never.csv NO_FILE ${work}/never.csv
         STDERR "graphbuild: error: ${work}/bad_votes.json:1:92: trials[0].chosen[1]: \"x\" is not one of the clips")
cli_test(fit_missing_clip EXIT 1 NEEDS demo_votes ARGS fit --clips ${demo}/walk_normal.bvh --votes ${work}/votes.json --out ${work}/never.json
         NO_FILE ${work}/never.json
         STDERR "graphbuild: error: ${work}/votes.json: clip 'walk_brisk' is not among the --clips files")
cli_test(info_empty_folder EXIT 1 ARGS info ${work}/empty STDERR "graphbuild: error: ${work}/empty: no .bvh files in this folder")
cli_test(info_folder EXIT 0 NEEDS demo_walks ARGS info --json ${work}/demo STDOUT "walk_brisk.*walk_normal.*walk_slow.*walk_turn_left.*walk_turn_right")

# One convention at every boundary: outputs that would clobber inputs or each other, all or none,
# clip lists, ambiguous names, rates written with six digits, and the checks on a graph's clips.
cli_test(build_out_twice EXIT 1 NEEDS demo_walks ARGS build ${work}/demo --out ${work}/twice.json --dot ${work}/twice.json
         NO_FILE ${work}/twice.json STDERR "graphbuild: error: ${work}/twice.json: is named twice as an output of this run")
cli_test(build_out_is_input EXIT 1 NEEDS demo_walks ARGS build ${work}/demo --out ${work}/demo/walk_slow.bvh
         STDERR "graphbuild: error: ${work}/demo/walk_slow.bvh: is also an input of this run; it would be overwritten")
# A folder where a file is to go passes the checks before the work and fails as the outputs are
# written: then none of them is.
cli_test(build_all_or_none EXIT 1 NEEDS demo_walks ARGS build ${work}/demo --quiet --out ${work}/none.json
         --dot ${work}/demo NO_FILE ${work}/none.json
         STDERR "graphbuild: error: ${work}/demo: is a folder, not a file to write")
cli_test(build_folder_missing EXIT 1 NEEDS demo_walks ARGS build ${work}/demo --out ${work}/no/such/dir/g.json
         STDERR "graphbuild: error: ${work}/no/such/dir/g.json: cannot be written: the folder ${work}/no/such/dir does not exist")
cli_test(period_loop_is_input EXIT 1 ARGS period ${bandai} --loop-out ${bandai}
         STDERR "graphbuild: error: ${bandai}: is also an input of this run; it would be overwritten")
cli_test(synth_out_is_a_clip EXIT 1 NEEDS demo_graph ARGS synth ${work}/graph.json --seconds 1 --out ${work}/demo/walk_brisk.bvh
         STDERR "graphbuild: error: ${work}/demo/walk_brisk.bvh: is also an input of this run; it would be overwritten")
cli_test(fit_out_is_votes EXIT 1 NEEDS demo_votes ARGS fit --clips ${demo}/walk_normal.bvh --votes ${work}/votes.json
         --out ${work}/votes.json STDERR "graphbuild: error: ${work}/votes.json: is also an input of this run; it would be overwritten")
file(WRITE ${work}/zero_metric.json "{\"terms\": {}}")
cli_test(fit_zero_metric EXIT 1 NEEDS demo_votes ARGS fit --clips ${demo}/walk_normal.bvh ${demo}/walk_brisk.bvh ${demo}/walk_slow.bvh
         ${demo}/walk_turn_left.bvh ${demo}/walk_turn_right.bvh --votes ${work}/votes.json --metric ${work}/zero_metric.json
         --measure abs --starts 2 --folds 0 --out ${work}/never.json NO_FILE ${work}/never.json
         STDERR "graphbuild: error: fit: no term to fit: every chosen term has no scored point (the starting metric weighs none of them)")
cli_test(fit_no_terms EXIT 2 NEEDS demo_votes ARGS fit --clips ${demo}/walk_normal.bvh --votes ${work}/votes.json --terms ,
         --out ${work}/never.json
         STDERR "graphbuild: error: --terms: names no term; expected some of angles, positions, velocities\n(graphbuild --help, or graphbuild COMMAND --help)")
file(WRITE ${work}/clips.txt "# two of the demo walks\ndemo/walk_normal.bvh\n\ndemo/walk_slow.bvh\n")
cli_test(info_clip_list EXIT 0 NEEDS demo_walks ARGS info --json @${work}/clips.txt
         STDOUT "\"name\": \"walk_normal\",.*\"name\": \"walk_slow\",")
file(WRITE ${work}/clips_missing.txt "demo/walk_normal.bvh\n# gone:\ndemo/walk_gone.bvh\n")
cli_test(clip_list_missing_file EXIT 1 NEEDS demo_walks ARGS info @${work}/clips_missing.txt
         STDERR "graphbuild: error: ${work}/clips_missing.txt:3:1: ${work}/demo/walk_gone.bvh: no such file")
file(MAKE_DIRECTORY ${work}/again)
file(COPY ${data}/walk_styles/bandai_namco_1/dataset-1_walk_active_001.bvh DESTINATION ${work}/again)
cli_test(distances_same_base_name EXIT 1 ARGS distances ${bandai} ${work}/again/dataset-1_walk_active_001.bvh
         STDERR "graphbuild: error: ${work}/again/dataset-1_walk_active_001.bvh: has the base name of ${bandai}; clips are known by their base names, so rename one")
cli_test(build_file_twice EXIT 1 ARGS build ${work}/../work/again/dataset-1_walk_active_001.bvh ${work}/again
         STDERR "graphbuild: error: ${work}/again/dataset-1_walk_active_001.bvh: is given twice (also as ${work}/../work/again/dataset-1_walk_active_001.bvh)")
file(WRITE ${work}/fps60.json "{\"fps\": 60}")
cli_test(period_at_60_fps EXIT 0 ARGS period ${bandai} --metric ${work}/fps60.json --loop-out ${work}/loop60.bvh
         FILE ${work}/loop60.bvh "Frame Time: 0.016666")
set_tests_properties(cli.period_at_60_fps PROPERTIES FIXTURES_SETUP loop60)
cli_test(matrix_30_against_60_fps EXIT 0 NEEDS loop60 ARGS matrix ${bandai} ${work}/loop60.bvh --metric ${work}/fps60.json
         --csv ${work}/m60.csv FILE ${work}/m60.csv "^[0-9.e+-]+,")
file(WRITE ${work}/own_rate.json "{\"fps\": null}")
cli_test(matrix_rates_differ EXIT 1 NEEDS loop60 ARGS matrix ${bandai} ${work}/loop60.bvh --metric ${work}/own_rate.json
         STDERR "graphbuild: error: loop60: its frame rate differs from dataset-1_walk_active_001's; set the metric's fps to score clips of different rates")
cli_test(inspect_check EXIT 0 NEEDS demo_graph ARGS inspect ${work}/graph.json --check
         STDERR "${work}/graph.json: the graph and its 5 clips check out")
cli_test(inspect_check_elsewhere EXIT 1 NEEDS demo_graph ARGS inspect ${work}/graph.json --check --clips-root ${work}/empty
         STDERR "graphbuild: error: ${work}/empty/walk_brisk.bvh: cannot open file")

# Walks an animator would accept: a log of what played, feet locked by default, rates, evaluate.
cli_test(synth_log EXIT 0 NEEDS demo_graph ARGS synth ${work}/graph.json --seconds 4 --seed 2 --out ${work}/logged.bvh
         --log ${work}/walk_log.json FILE ${work}/walk_log.json "\"format\": \"motiongraph-walk/1\",.*\"segments\": \\[")
set_tests_properties(cli.synth_log PROPERTIES FIXTURES_SETUP demo_log)
cli_test(evaluate_walk EXIT 0 NEEDS demo_log ARGS evaluate ${work}/logged.bvh --log ${work}/walk_log.json --reference ${work}/demo --json
         STDOUT "\"measures\": {.*\"drift_median\": [0-9.e+-]+,.*\"blended_share\": [0-9.e+-]+.*\"reference\": {")
cli_test(synth_start_clip EXIT 0 NEEDS demo_graph ARGS synth ${work}/graph.json --seconds 2 --start-clip walk_slow --no-foot-lock
         --fps 60 --out ${work}/slow60.bvh FILE ${work}/slow60.bvh "Frames: 119\nFrame Time: 0.016666")
cli_test(synth_unknown_start_clip EXIT 2 NEEDS demo_graph ARGS synth ${work}/graph.json --start-clip nowhere --out ${work}/never.bvh
         STDERR "graphbuild: error: --start-clip: no clip of the graph is named 'nowhere'\n(graphbuild --help, or graphbuild COMMAND --help)")
cli_test(synth_start_frame_past_the_nodes EXIT 2 NEEDS demo_graph ARGS synth ${work}/graph.json --start-clip walk_slow --start-frame 100000 --out ${work}/never.bvh
         STDERR "graphbuild: error: --start-frame: clip 'walk_slow' has no node at or after it\n(graphbuild --help, or graphbuild COMMAND --help)")
cli_test(synth_seconds_not_a_number EXIT 2 NEEDS demo_graph ARGS synth ${work}/graph.json --seconds abc --out ${work}/never.bvh
         STDERR "graphbuild: error: --seconds: expected a number in [0.001, 86400], got abc\n(graphbuild --help, or graphbuild COMMAND --help)")
cli_test(synth_negative_seed EXIT 2 NEEDS demo_graph ARGS synth ${work}/graph.json --seed -1 --out ${work}/never.bvh
         STDERR "graphbuild: error: --seed: must be a whole number from 0 to 18446744073709551615, got -1\n(graphbuild --help, or graphbuild COMMAND --help)")
cli_test(synth_bad_fps EXIT 2 NEEDS demo_graph ARGS synth ${work}/graph.json --fps fast --out ${work}/never.bvh
         STDERR "graphbuild: error: --fps: expected a number or 'source', found 'fast'\n(graphbuild --help, or graphbuild COMMAND --help)")
cli_test(synth_log_is_graph EXIT 1 NEEDS demo_graph ARGS synth ${work}/graph.json --out ${work}/w.bvh --log ${work}/graph.json
         STDERR "graphbuild: error: ${work}/graph.json: is also an input of this run; it would be overwritten")
file(WRITE ${work}/bad_log.json "{\"format\": \"motiongraph-walk/1\", \"frames\": -3}")
cli_test(evaluate_log_of_another_walk EXIT 1 ARGS evaluate ${work}/walk.bvh --log ${work}/walk_log.json
         STDERR "graphbuild: error: ${work}/walk_log.json: is the log of a 4.000000 s walk; ${work}/walk.bvh is 5.000000 s")
set_tests_properties(cli.evaluate_log_of_another_walk PROPERTIES FIXTURES_REQUIRED "demo_log;demo_walk")
cli_test(evaluate_bad_log EXIT 1 NEEDS demo_log ARGS evaluate ${work}/logged.bvh --log ${work}/bad_log.json
         STDERR "graphbuild: error: ${work}/bad_log.json:1:44: frames: expected a whole number in [0, 100000000], found -3")

# Walks that go where they are asked: a path, a goal, and bad PATH.json files.
file(WRITE ${work}/line.json "{\"points\": [[0, 0], [0, 300], [150, 450]]}")
file(WRITE ${work}/one_point.json "{\"points\": [[0, 0]]}")
file(WRITE ${work}/points_not_array.json "{\"points\": 3}")
file(WRITE ${work}/nan_point.json "{\"points\": [[0, 0], [NaN, 1]]}")
file(WRITE ${work}/empty_path.json "")
cli_test(path_demo EXIT 0 NEEDS demo_graph ARGS path ${work}/graph.json --path ${work}/line.json --out ${work}/path.bvh
         --log ${work}/path_log.json STDOUT "^[0-9.]+ s of motion \\([0-9]+ frames\\)\\; from the path: mean [0-9.e+-]+, largest"
         FILE ${work}/path_log.json "\"format\": \"motiongraph-walk/1\",.*\"segments\": \\[")
cli_test(path_goal_json EXIT 0 NEEDS demo_graph ARGS path ${work}/graph.json --goal=-200,300 --facing 90 --out ${work}/goal.bvh --json
         STDOUT "\"end_distance\": [0-9.e+-]+,\n  \"ended_near\": (true|false),\n  \"final_facing_degrees\": [0-9.e+-]+,\n  \"searches\": [0-9]+,\n  \"expansions\": [0-9]+")
cli_test(path_one_point EXIT 1 NEEDS demo_graph ARGS path ${work}/graph.json --path ${work}/one_point.json --out ${work}/never.bvh
         NO_FILE ${work}/never.bvh
         STDERR "graphbuild: error: ${work}/one_point.json:1:12: points: expected 2 to 1000000 items, found 1")
cli_test(path_points_not_array EXIT 1 NEEDS demo_graph ARGS path ${work}/graph.json --path ${work}/points_not_array.json --out ${work}/never.bvh
         STDERR "graphbuild: error: ${work}/points_not_array.json:1:12: points: expected an array, found 3")
cli_test(path_nan EXIT 1 NEEDS demo_graph ARGS path ${work}/graph.json --path ${work}/nan_point.json --out ${work}/never.bvh
         STDERR_MATCHES "^graphbuild: error: ${work}/nan_point.json:1:22: not valid JSON")
cli_test(path_empty EXIT 1 NEEDS demo_graph ARGS path ${work}/graph.json --path ${work}/empty_path.json --out ${work}/never.bvh
         STDERR_MATCHES "^graphbuild: error: ${work}/empty_path.json:1:1: ")
cli_test(path_bad_goal EXIT 2 NEEDS demo_graph ARGS path ${work}/graph.json --goal 3 --out ${work}/never.bvh
         STDERR "graphbuild: error: --goal: expected X,Z (two numbers within ±1e9), found '3'\n(graphbuild --help, or graphbuild COMMAND --help)")
cli_test(path_goal_at_the_start EXIT 2 NEEDS demo_graph ARGS path ${work}/graph.json --goal 0,0 --out ${work}/never.bvh
         STDERR "graphbuild: error: --goal: is where the walk starts: 0,0\n(graphbuild --help, or graphbuild COMMAND --help)")
cli_test(path_search_runs_out EXIT 2 NEEDS demo_graph ARGS path ${work}/graph.json --path ${work}/line.json --max-expansions 1 --out ${work}/never.bvh
         STDERR "graphbuild: error: --max-expansions: ran out before any walk reached the search's horizon")
cli_test(path_unknown_start_clip EXIT 2 NEEDS demo_graph ARGS path ${work}/graph.json --path ${work}/line.json --start-clip nowhere --out ${work}/never.bvh
         STDERR "graphbuild: error: --start-clip: no clip of the graph is named 'nowhere'\n(graphbuild --help, or graphbuild COMMAND --help)")
cli_test(path_start_frame_past_the_nodes EXIT 2 NEEDS demo_graph ARGS path ${work}/graph.json --path ${work}/line.json --start-clip walk_slow --start-frame 100000 --out ${work}/never.bvh
         STDERR "graphbuild: error: --start-frame: clip 'walk_slow' has no node at or after it\n(graphbuild --help, or graphbuild COMMAND --help)")
cli_test(path_needs_a_path EXIT 2 NEEDS demo_graph ARGS path ${work}/graph.json --out ${work}/never.bvh
         STDERR "graphbuild: error: --path or --goal is required\n(graphbuild --help, or graphbuild COMMAND --help)")
cli_test(path_out_is_the_path EXIT 1 NEEDS demo_graph ARGS path ${work}/graph.json --path ${work}/line.json --out ${work}/line.json
         STDERR "graphbuild: error: ${work}/line.json: is also an input of this run; it would be overwritten")
cli_test(path_commit_past_horizon EXIT 2 NEEDS demo_graph ARGS path ${work}/graph.json --path ${work}/line.json --horizon 1 --commit 2 --out ${work}/never.bvh
         STDERR "graphbuild: error: --commit: must be in (0, the horizon]")
cli_test(path_steering_nan EXIT 2 NEEDS demo_graph ARGS path ${work}/graph.json --path ${work}/line.json --steering nan --out ${work}/never.bvh
         NO_FILE ${work}/never.bvh
         STDERR "graphbuild: error: --steering: must be in [0, 57.29], got nan\n(graphbuild --help, or graphbuild COMMAND --help)")
cli_test(path_steering_too_fast EXIT 2 NEEDS demo_graph ARGS path ${work}/graph.json --path ${work}/line.json --steering 90 --out ${work}/never.bvh
         NO_FILE ${work}/never.bvh STDERR_MATCHES "^graphbuild: error: --steering: must be in \\[0, 57.29\\], got 90\n")
cli_test(path_steering_logged EXIT 0 NEEDS demo_graph ARGS path ${work}/graph.json --path ${work}/line.json --out ${work}/steered.bvh
         --log ${work}/steered_log.json FILE ${work}/steered_log.json "\"turns\": \\[")
cli_test(path_to_stdout EXIT 0 NEEDS demo_graph ARGS path ${work}/graph.json --path ${work}/line.json --out -
         STDOUT "^HIERARCHY\n.*[0-9]\n$" STDERR_MATCHES "^[0-9.]+ s of motion")
cli_test(path_out_and_log_on_stdout EXIT 1 NEEDS demo_graph ARGS path ${work}/graph.json --path ${work}/line.json --out - --log -
         STDERR "graphbuild: error: -: standard output is named twice as an output of this run")
cli_test(path_goal_hex EXIT 2 NEEDS demo_graph ARGS path ${work}/graph.json --goal 0x10,0 --out ${work}/never.bvh
         STDERR_MATCHES "^graphbuild: error: --goal: expected X,Z")
# PATH.json files the tests use match the documented schema, and the schema refuses a bad one.
add_test(NAME cli.path_json_matches_schema
         COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/validate_json.py ${PROJECT_SOURCE_DIR}/docs/path.schema.json
                 ${work}/line.json)
add_test(NAME cli.path_schema_rejects_one_point
         COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/validate_json.py ${PROJECT_SOURCE_DIR}/docs/path.schema.json
                 ${work}/one_point.json)
set_tests_properties(cli.path_schema_rejects_one_point PROPERTIES PASS_REGULAR_EXPRESSION "one_point\\.json: points: \\[\\[0, 0\\]\\] is too short")

# Copies started by srun without MPI's process management would each do the whole job.
cli_test(srun_without_mpi EXIT 1 ARGS build ${bandai} --out ${work}/srun_refused.json NO_FILE ${work}/srun_refused.json
         STDERR_MATCHES "^graphbuild: error: srun: (started 4 copies without MPI's process management|this graphbuild was built without MPI, so each of the 4 ranks)")
set_tests_properties(cli.srun_without_mpi PROPERTIES ENVIRONMENT SLURM_STEP_NUM_TASKS=4)
if(NOT MOTION_MPI)
  # A graphbuild without MPI refuses to be one of several ranks: each would do the whole job.
  cli_test(mpi_not_built EXIT 1 ARGS build ${bandai} --out ${work}/mpi_refused.json NO_FILE ${work}/mpi_refused.json
           STDERR "graphbuild: error: mpirun: this graphbuild was built without MPI, so each of the 2 ranks would do the whole job; build with -DMOTION_MPI=ON (docs/cluster.md)")
  set_tests_properties(cli.mpi_not_built PROPERTIES ENVIRONMENT OMPI_COMM_WORLD_SIZE=2)
endif()

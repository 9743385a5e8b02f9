# The examples are part of the documentation: build them and run them.
if(TARGET abt-quickstart)
  add_test(NAME examples.quickstart COMMAND abt-quickstart)
  set_tests_properties(examples.quickstart PROPERTIES
    PASS_REGULAR_EXPRESSION "(escaped|fell in the pit), total reward")
endif()

# sar-mission: each command once, on the built-in scenario, with a small
# planner budget; the checks are on what it prints and the files it writes.
if(TARGET sar-mission)
  set(_sar_out "${CMAKE_CURRENT_BINARY_DIR}/sar-mission")
  add_test(NAME examples.sar_mission.run
    COMMAND sar-mission run --mode hybrid --site L1 --seed 2 --episodes 300
            --boot-episodes 2000 --out "${_sar_out}/run")
  set_tests_properties(examples.sar_mission.run PROPERTIES
    PASS_REGULAR_EXPRESSION "hybrid mode, victim L1, detector rgb-mobilenet-ssd, preset revised \\(zeta 0\\.60\\).*survey complete.*run\\.json")
  add_test(NAME examples.sar_mission.evaluate
    COMMAND sar-mission evaluate --runs 2 --mode mission,hybrid --site L1,L2 --episodes 200
            --boot-episodes 1000 --out "${_sar_out}/evaluate")
  set_tests_properties(examples.sar_mission.evaluate PROPERTIES
    PASS_REGULAR_EXPRESSION "\\| mission \\(L1\\) \\| 2 \\|.*\\| hybrid \\(L2\\) \\| 2 \\|.*8 runs in.*tables\\.md.*summary\\.svg.*heatmap-hybrid-L2\\.svg")
  add_test(NAME examples.sar_mission.plan
    COMMAND sar-mission plan --out "${_sar_out}/survey.plan")
  set_tests_properties(examples.sar_mission.plan PROPERTIES
    PASS_REGULAR_EXPRESSION "10 waypoints, 330\\.9 m at 16\\.0 m")
  # onboard: the flight controller as the ROS node flies it, against the
  # simulated UAV; with the built-in configuration it reports the victim at
  # L1 (seed 1) and, as in the paper's hybrid mode, flies the survey to its
  # end. (No ';' in these patterns: ctest splits the property's value there
  # into patterns of which any one would do.)
  add_test(NAME examples.sar_mission.onboard
    COMMAND sar-mission onboard --site L1 --seed 1 --out "${_sar_out}/onboard")
  set_tests_properties(examples.sar_mission.onboard PROPERTIES
    PASS_REGULAR_EXPRESSION "hybrid mode, victim L1.*frames. survey complete\n.*0 late.*faults: none.*[0-2]\.[0-9] m from the truth.*run\.json")
  file(WRITE "${_sar_out}/bad-onboard.yaml" "onboard:\n  step_deadline_ms: 0\n")
  add_test(NAME examples.sar_mission.onboard_bad_config
    COMMAND sar-mission onboard --config "${_sar_out}/bad-onboard.yaml")
  set_tests_properties(examples.sar_mission.onboard_bad_config PROPERTIES
    PASS_REGULAR_EXPRESSION "bad-onboard\.yaml:2:21: onboard\.step_deadline_ms: must be at least 1, got 0")
  # The paper's preset, for its tables: its zeta, not the detector's.
  add_test(NAME examples.sar_mission.paper_preset
    COMMAND sar-mission run --mode hybrid --site L2 --preset paper --episodes 300
            --boot-episodes 2000 --out "${_sar_out}/paper")
  set_tests_properties(examples.sar_mission.paper_preset PROPERTIES
    PASS_REGULAR_EXPRESSION "detector rgb-mobilenet-ssd, preset paper \\(zeta 0\\.85\\)")
  add_test(NAME examples.sar_mission.bad_preset COMMAND sar-mission run --preset best)
  set_tests_properties(examples.sar_mission.bad_preset PROPERTIES
    PASS_REGULAR_EXPRESSION "--preset: best not in \\{revised,paper\\}")
  add_test(NAME examples.sar_mission.bad_default_margin
    COMMAND sar-mission run --mode offboard --default-margin -1)
  set_tests_properties(examples.sar_mission.bad_default_margin PROPERTIES
    PASS_REGULAR_EXPRESSION "mission\\.planner\\.default_margin: must be >= 0, got -1")
  add_test(NAME examples.sar_mission.bad_mode COMMAND sar-mission run --mode survey)
  set_tests_properties(examples.sar_mission.bad_mode PROPERTIES
    PASS_REGULAR_EXPRESSION "unknown flight mode \"survey\"")
  add_test(NAME examples.sar_mission.bad_scenario
    COMMAND sar-mission run --scenario "${_sar_out}/missing.yaml")
  set_tests_properties(examples.sar_mission.bad_scenario PROPERTIES
    PASS_REGULAR_EXPRESSION "missing\\.yaml: cannot open the scenario file")
  # --site x,y: two whole numbers, and a place where the victim can lie.
  foreach(_case
      "5abc,6|expected a site name or x,y, two finite numbers in metres"
      "1,2,3|expected a site name or x,y, two finite numbers in metres"
      "12,44|\\(12, 44\\) is inside the obstacle 'tree'"
      "90,10|\\(90, 10\\) is outside the survey area")
    string(REPLACE "|" ";" _case "${_case}")
    list(GET _case 0 _site)
    list(GET _case 1 _expect)
    string(MAKE_C_IDENTIFIER "${_site}" _name)
    add_test(NAME examples.sar_mission.bad_site_${_name}
      COMMAND sar-mission run --mode mission --site ${_site} --out "${_sar_out}/bad-site")
    set_tests_properties(examples.sar_mission.bad_site_${_name} PROPERTIES
      PASS_REGULAR_EXPRESSION "sar-mission: error: --site ${_site}: ${_expect}")
  endforeach()
  # A scenario with its own site names: evaluate and run fly them without
  # --site. A key given twice is refused at its second place.
  string(CONCAT _own "survey:\n  corners: [{lat: -27.3892765, lon: 152.8727722}, {lat: -27.3892746, lon: 152.8730164},\n"
           "            {lat: -27.3887138, lon: 152.8730164}, {lat: -27.3887138, lon: 152.8727722}]\n")
  file(WRITE "${_sar_out}/own-sites.yaml" "${_own}"
       "world:\n  sites:\n    - {name: open, position: [20, 8]}\n    - {name: edge, position: [2, 60]}\n")
  add_test(NAME examples.sar_mission.evaluate_own_sites
    COMMAND sar-mission evaluate --scenario "${_sar_out}/own-sites.yaml" --runs 1 --mode mission
            --episodes 50 --boot-episodes 100 --no-progress --out "${_sar_out}/own-sites")
  set_tests_properties(examples.sar_mission.evaluate_own_sites PROPERTIES
    PASS_REGULAR_EXPRESSION "\\| mission \\(open\\) \\| 1 \\|.*\\| mission \\(edge\\) \\| 1 \\|.*2 runs in")
  add_test(NAME examples.sar_mission.run_own_first_site
    COMMAND sar-mission run --scenario "${_sar_out}/own-sites.yaml" --mode mission
            --out "${_sar_out}/own-run")
  set_tests_properties(examples.sar_mission.run_own_first_site PROPERTIES
    PASS_REGULAR_EXPRESSION "mission mode, victim open,")
  file(WRITE "${_sar_out}/twice.yaml" "${_own}" "  altitude: 16\n  altitude: 12\n")
  add_test(NAME examples.sar_mission.key_twice
    COMMAND sar-mission plan --scenario "${_sar_out}/twice.yaml" --out "${_sar_out}/twice.plan")
  set_tests_properties(examples.sar_mission.key_twice PROPERTIES
    PASS_REGULAR_EXPRESSION "twice\\.yaml:5:3: survey\\.altitude: the key is given twice in one mapping \\(first on line 4\\)")
endif()

# embed: the solver inside a host's fixed-rate loop. The checks are on what it
# prints, never on timings: deadline misses are reported, not failures.
if(TARGET abt-embed)
  # An episode budget and a seed: the same run everywhere, which docks.
  add_test(NAME examples.embed.docks
    COMMAND abt-embed --episodes 2000 --seed 3 --period-ms 20 --cycles 40)
  set_tests_properties(examples.embed.docks PROPERTIES
    PASS_REGULAR_EXPRESSION "cycle  6  sensor 8 .*-> dock .*\nembed: docked at the charger in cycle 6, 0 bumps. 7 cycles, deadline kept in [0-9]+, missed in [0-9]+")
  # The operator thread presses abort after one cycle: improve() reports stopped.
  add_test(NAME examples.embed.abort
    COMMAND abt-embed --episodes 2000 --seed 3 --period-ms 50 --abort-after 1)
  set_tests_properties(examples.embed.abort PROPERTIES
    PASS_REGULAR_EXPRESSION "improve stopped .*-> wait .*\nembed: planning stopped by the operator in cycle [0-9]+ \\(abort pressed after 1 cycle\\)")
  # Planning to the cycle's deadline (wall clock): whatever it does, it ends
  # with the summary.
  add_test(NAME examples.embed.deadline COMMAND abt-embed --cycles 3 --period-ms 20 --seed 3)
  set_tests_properties(examples.embed.deadline PROPERTIES
    PASS_REGULAR_EXPRESSION "embed: [^\n]*. [1-3] cycles, deadline kept in [0-3], missed in [0-3], longest cycle [0-9.]+ ms of 20 ms")
  add_test(NAME examples.embed.bad_value COMMAND abt-embed --cycles zero)
  set_tests_properties(examples.embed.bad_value PROPERTIES
    PASS_REGULAR_EXPRESSION "abt-embed: --cycles needs a whole number from 1 to 1000000, got \"zero\"")
  add_test(NAME examples.embed.unknown_option COMMAND abt-embed --speed 3)
  set_tests_properties(examples.embed.unknown_option PROPERTIES
    PASS_REGULAR_EXPRESSION "abt-embed: unknown option \"--speed\"")
endif()

# Every test here runs an example program.
get_property(_abt_example_tests DIRECTORY PROPERTY TESTS)
if(_abt_example_tests)
  set_tests_properties(${_abt_example_tests} PROPERTIES LABELS examples)
endif()

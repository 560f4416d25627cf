# Bad inputs, as a hostile user would try them: each a mutation of a shipped file fed to its
# loader (tests/bad_input/harness.h: Load), or a command line of s4c. Read by
# tests/bad_input/bad_input_test.cc; `scripts/probe-bad-input` prints the table of kinds.
#
# A probe: name; a mutation of the group's `file` (a copy of the shipped data; paths in it
# resolve to the copies): replace: [from, to] (or a list of pairs; first occurrence, must be
# there), drop: <text> (every line holding it), append, prepend, text (the whole file),
# missing: true, garbage: <bytes>, truncate: <bytes>, duplicate_first_key: true, pad_mb: <MB>,
# nested: [after, open, close, depth] (open*depth close*depth right after the first `after`);
# or args: [a command line of s4c]; `values:` makes one probe per value ({v} in the probe).
# Placeholders: {v}, {file} (the mutated file), {data} (the copy's root), {models}, {out} (a
# fresh path for output), {outfile} (an existing regular file).
# expect: substrings the refusal must hold (a file probe's refusal must also name its file);
# accept: true for a valid-but-unusual input that must load (say why).
# names: <text> replaces the file's name in what a refusal must hold (a probe whose mistake is a
# reference to another file: that file's name is the clear thing to say).
# needs: <area> marks a probe whose fix is not on this branch; the areas listed in `pending` are
# skipped by the default test (the table shows them apart). After merging an area's branch,
# remove it from this one list. The areas (issue 12's parts):
#   strict   duplicate keys in every loader, whole numbers, seeds in range (part E)
#   cli      every numeric flag checked, with the flag named; --lock (part E)
#   limits   stated limits on duration, timestep, trials and file sizes (part E)
#   params   identified-parameter files validated (part D)
#   urdf     missing, zero or non-finite URDF limits refused (part D)
#   writers  output written atomically and checked (part B)
#   open     found by these probes and owned by no part: for the integrator to assign
pending: []

# Mutations every file of a kind gets (a group's `generic:`).
generic:
  yaml:
    - {name: missing file, missing: true, expect: ["not found"]}
    - {name: empty file, text: "", expect: []}
    - {name: only a comment, text: "# nothing here\n", expect: []}
    - {name: top-level list, text: "- 1\n- 2\n", expect: ["expected a mapping at the top level"]}
    - {name: top-level scalar, text: "just words\n", expect: ["expected a mapping at the top level"]}
    - {name: unknown top-level key, append: "\nbogus_key: 1\n", expect: ["bogus_key", "unknown key", "allowed"]}
    - {name: duplicate first key, duplicate_first_key: true, expect: ["duplicate key (first on line"]}
    - {name: unclosed flow list, append: "\nextra: [1, 2\n", expect: ["not valid YAML"]}
    - {name: binary bytes, garbage: 200, expect: []}
    - {name: truncated to 7 bytes, truncate: 7, expect: []}
    - {name: deep nesting, append: "\nbogus_key: [[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[1]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]\n", expect: ["bogus_key", "unknown key"]}
  xml:
    - {name: missing file, missing: true, expect: []}
    - {name: empty file, text: "", expect: []}
    - {name: not a robot, text: "<foo/>\n", expect: []}
    - {name: binary bytes, garbage: 300, expect: []}
    - {name: truncated to 2000 bytes, truncate: 2000, expect: []}
  # Once per kind (not per file): a file far beyond any real one must be refused by its size.
  size:
    - {name: file of 60 MB, pad_mb: 60, expect: ["60.0 MiB", "expected at most 2 MiB"], needs: limits, timeout: 30}

groups:
  # --- URDF -----------------------------------------------------------------------------------
  - kind: urdf
    file: models/wam/leader.urdf
    load: urdf
    generic: [xml, size]
    probes:
      - {name: "J1 effort {v}", replace: ['effort="63.0"', 'effort="{v}"'], values: ["-1", "inf", "nan", "1e400", "abc"],
         expect: ["wam_j1", "effort"]}
      - {name: "J1 effort 0", replace: ['effort="63.0"', 'effort="0"'], expect: ["wam_j1", "effort"], needs: urdf}
      - {name: "J2 velocity {v}", replace: ['effort="84.0" velocity="2.0"', 'effort="84.0" velocity="{v}"'], values: ["-2", "inf", "nan"],
         expect: ["wam_j2", "velocity"]}
      - {name: "J2 velocity 0", replace: ['effort="84.0" velocity="2.0"', 'effort="84.0" velocity="0"'], expect: ["wam_j2", "velocity"], needs: urdf}
      - {name: J3 limit without effort and velocity, replace: ['lower="-2.8" upper="2.8" effort="50.0" velocity="2.0"', 'lower="-2.8" upper="2.8"'],
         expect: ["wam_j3", "effort"]}
      - {name: J4 lower above upper, replace: ['lower="-0.9" upper="3.141592653589793"', 'lower="3.2" upper="-0.9"'],
         expect: ["wam_j4", "lower"]}
      - {name: J1 without a limit tag, replace: ['<limit lower="-2.6" upper="2.6" effort="63.0" velocity="2.0"/>', ''],
         expect: ["wam_j1", "limit"]}
      - {name: "link 1 mass {v}", replace: ['<mass value="10.7677"/>', '<mass value="{v}"/>'], values: ["-10.7677", "0", "nan", "inf"],
         expect: ["mass"]}
      - {name: link 1 inertia not positive, replace: ['ixx="0.13488033"', 'ixx="-0.13488033"'], expect: ["inertia"]}
      - {name: controlled joint renamed, replace: ['<joint name="wam_j2" type="revolute">', '<joint name="wam_jX" type="revolute">'],
         expect: ["wam_j2"]}
      - {name: J2 made fixed, replace: ['<joint name="wam_j2" type="revolute">', '<joint name="wam_j2" type="fixed">'], expect: ["wam_j2"]}
      - {name: J2 of an unknown type, replace: ['<joint name="wam_j2" type="revolute">', '<joint name="wam_j2" type="twisty">'], expect: []}
      - {name: a second root link, replace: ['</robot>', '<link name="orphan"/></robot>'], expect: []}
      # urdfdom's parse time grows faster than the depth: 18237 levels (110 kB) took 16.7 s.
      - {name: elements nested 18000 deep, nested: ["<visual>", "<a>", "</a>", 18000], expect: ["depth"], timeout: 10}
      - {name: J1 limits far apart but finite, replace: ['lower="-2.6" upper="2.6"', 'lower="-6.2" upper="6.2"'], accept: true,
         why: a wide range that is still finite and ordered}
  - {kind: urdf, file: models/wam/follower.urdf, load: urdf, generic: [xml], probes: []}
  - {kind: urdf, file: models/wam/leader_haptic.urdf, load: urdf, generic: [xml], probes: []}

  # --- arm files ------------------------------------------------------------------------------
  - kind: arm
    file: models/wam/leader.yaml
    load: arm
    generic: [yaml, size]
    probes:
      - {name: "home[0] = {v}", replace: ["home: [0.0,", "home: [{v},"], values: [.nan, .inf, -.inf, abc, "[1]", "{a: 1}", "1e999", "0x1p3q"],
         expect: [":8: home[0]: expected a", "found"]}
      - {name: home of 3 values, replace: ["home: [0.0, -2.0, 0.0, 3.13]", "home: [0.0, -2.0, 0.0]"], expect: ["home", "expected 4", "found 3"]}
      - {name: home of 5 values, replace: ["home: [0.0, -2.0, 0.0, 3.13]", "home: [0.0, -2.0, 0.0, 3.13, 0.0]"], expect: ["home", "expected 4", "found 5"]}
      - {name: home outside the joint limits, replace: ["home: [0.0, -2.0, 0.0, 3.13]", "home: [0.0, -20.0, 0.0, 3.13]"], expect: ["home[1]", "-20"]}
      - {name: home as a mapping, replace: ["home: [0.0, -2.0, 0.0, 3.13]", "home: {j1: 0}"], expect: [":8: home: expected a list of numbers, found a mapping"]}
      - {name: no home, drop: "home:", expect: ["home", "missing"]}
      - {name: no urdf, drop: "urdf:", expect: ["urdf", "missing"]}
      - {name: urdf that does not exist, replace: ["urdf: leader.urdf", "urdf: nowhere.urdf"], expect: ["nowhere.urdf"], names: nowhere.urdf}
      - {name: urdf is a folder, replace: ["urdf: leader.urdf", "urdf: ."], expect: ["models/wam/", "not a valid URDF"], names: "models/wam/"}
      - {name: urdf of a number, replace: ["urdf: leader.urdf", "urdf: [1, 2]"], expect: ["urdf", "expected"]}
      - {name: unknown base link, replace: ["base_link: wam_base", "base_link: wam_bas"], expect: ["wam_bas"]}
      - {name: unknown tip link, replace: ["tip_link: wam_tool", "tip_link: wam_toolz"], expect: ["wam_toolz"]}
      - {name: tip before base, replace: [["base_link: wam_base", "base_link: wam_tool"], ["tip_link: wam_tool ", "tip_link: wam_base "]], expect: []}
      - {name: controlled joint misspelled, replace: ["wam_j1, wam_j2, wam_j3, wam_j4]", "wam_j1, wam_j2, wam_jj3, wam_j4]"], expect: ["wam_jj3"]}
      - {name: controlled joint twice, replace: ["wam_j1, wam_j2, wam_j3, wam_j4]", "wam_j1, wam_j2, wam_j2, wam_j4]"], expect: ["wam_j2"]}
      - {name: controlled joints as a scalar, replace: ["controlled_joints: [wam_j1, wam_j2, wam_j3, wam_j4]", "controlled_joints: wam_j1"],
         expect: [":6: controlled_joints: expected a list, found 'wam_j1'"]}
      - {name: "locked joint value {v}", replace: ["locked_joints: {}", "locked_joints: {wam_j5: {v}}"], values: [.nan, abc],
         expect: ["locked_joints", "expected"]}
      - {name: locked joint that is controlled, replace: ["locked_joints: {}", "locked_joints: {wam_j2: 0.1}"], expect: ["wam_j2"]}
      - {name: locked joint that does not exist, replace: ["locked_joints: {}", "locked_joints: {wam_j99: 0.0}"], expect: ["wam_j99"]}
      - {name: misspelled key, replace: ["tip_link:", "tip_lnik:"], expect: ["tip_lnik: unknown key", "did you mean tip_link?"]}
      - {name: "excitation.lower[0] = {v}", replace: ["lower: [-2.3,", "lower: [{v},"], values: [.nan, -.inf, "true"],
         expect: [":14: excitation.lower[0]: expected a", "found"]}
      - {name: excitation lower above upper, replace: ["lower: [-2.3,", "lower: [2.4,"], expect: ["excitation", "lower"]}
      - {name: excitation velocity negative, replace: ["velocity: [2.0,", "velocity: [-2.0,"], expect: ["excitation.velocity[0]", "-2"]}
      - {name: excitation acceleration zero, replace: ["acceleration: [4.0,", "acceleration: [0.0,"], expect: ["excitation.acceleration[0]"]}
      - {name: excitation bounds of 3, replace: ["lower: [-2.3, -0.9, -2.5, -0.6]", "lower: [-2.3, -0.9, -2.5]"],
         expect: ["excitation.lower: expected 4 values, found 3"]}
      - {name: a value nested 100000 deep, nested: ["home: ", "[", "]", 100000], expect: [":8:", "nested 201 deep", "at most 200"]}
      - {name: home of -0, replace: ["home: [0.0,", "home: [-0.0,"], accept: true, why: -0 is zero}
      - {name: home with integer entries, replace: ["home: [0.0, -2.0, 0.0, 3.13]", "home: [0, -2, 0, 3.13]"], accept: true, why: integers are numbers}
      - {name: flow style rewritten as block, replace: ["home: [0.0, -2.0, 0.0, 3.13]", "home:\n  - 0.0\n  - -2.0\n  - 0.0\n  - 3.13"], accept: true,
         why: block and flow lists are the same YAML}
  - {kind: arm, file: models/wam/follower.yaml, load: arm, generic: [yaml],
     probes: [{name: "locked wam_j5 = {v}", replace: ["wam_j5: 0.0", "wam_j5: {v}"], values: [.nan, .inf, "[0]"], expect: ["locked_joints", "expected"]},
              {name: locked wam_j6 outside its limits, replace: ["wam_j6: 0.0", "wam_j6: 40.0"], expect: ["wam_j6", "40"]}]}
  - {kind: arm, file: models/wam/leader_haptic.yaml, load: arm, generic: [yaml], probes: []}

  # --- plant files ----------------------------------------------------------------------------
  - kind: plant
    file: models/scenes/teleop_plant.yaml
    load: plant
    generic: [yaml, size]
    generic_needs: {duplicate first key: strict}
    probes:
      - {name: "leader armature[0] = {v}", replace: ["armature: [0.205,", "armature: [{v},"], values: [.nan, .inf, "-0.205", abc, "[]"],
         expect: ["leader.armature[0]"]}
      - {name: "leader viscous[1] = {v}", replace: ["viscous: [0.548, 1.627", "viscous: [0.548, {v}"], values: [-1.627, .nan, 1e400],
         expect: ["leader.viscous[1]"]}
      - {name: leader coulomb of 3, replace: ["coulomb: [1.210, 0.647, 0.357, 0.581]", "coulomb: [1.210, 0.647, 0.357]"],
         expect: [":28: leader.coulomb: expected 4 values", "found 3"]}
      - {name: "stribeck_velocity {v}", replace: ["stribeck_velocity: 0.05", "stribeck_velocity: {v}"], values: ["0", "-0.05", .nan, "fast"],
         expect: ["leader.stribeck_velocity"]}
      - {name: "velocity_cutoff {v}", replace: ["velocity_cutoff: 180.0", "velocity_cutoff: {v}"], values: ["0", "-180", .inf],
         expect: ["leader.velocity_cutoff"]}
      - {name: torque_limit negative, replace: ["torque_limit: [0, 0, 0, 0]", "torque_limit: [-1, 0, 0, 0]"], expect: ["leader.torque_limit[0]"]}
      - {name: hold_damping negative, replace: ["hold_damping: [10.0,", "hold_damping: [-10.0,"], expect: ["leader.hold_damping[0]"]}
      - {name: encoder resolution zero, replace: ["encoder_resolution: [3.6522e-5,", "encoder_resolution: [0,"], accept: true,
         why: zero resolution means an exact encoder (the ideal plant)}
      - {name: torque noise negative, replace: ["torque_noise: [0.016,", "torque_noise: [-0.016,"], expect: ["leader.torque_noise[0]"]}
      - {name: no leader block, replace: ["leader:\n", "leadr:\n"], expect: ["leadr: unknown key", "did you mean leader?"]}
      - {name: misspelled key in a block, replace: ["  viscous: [0.548", "  viscuos: [0.548"], expect: ["leader.viscuos: unknown key", "did you mean viscous?"]}
      - {name: stiction below coulomb, replace: ["stiction: [1.5125,", "stiction: [0.5,"], expect: ["leader.stiction[0]"]}
  - {kind: plant, file: models/scenes/teleop_plant.yaml, load: plant, generic: [], probes: [
       {name: stiction equal to coulomb, replace: ["stiction: [1.5125,", "stiction: [1.210,"], accept: true, why: no breakaway peak is a valid friction curve}]}

  # --- scene files ----------------------------------------------------------------------------
  - kind: scene
    file: models/scenes/teleop.yaml
    load: scene
    generic: [yaml, size]
    probes:
      - {name: "timestep {v}", replace: ["timestep: 0.0005", "timestep: {v}"], values: ["0", "-0.0005", .nan, .inf, abc],
         expect: ["timestep"]}
      - {name: timestep 1e-9, replace: ["timestep: 0.0005", "timestep: 1e-9"], expect: ["timestep", "1e-09"], needs: limits}
      - {name: timestep not dividing the cycle, replace: ["timestep: 0.0005", "timestep: 0.0003"], expect: ["timestep", "0.0003"]}
      - {name: timestep longer than the cycle, replace: ["timestep: 0.0005", "timestep: 0.004"], expect: ["timestep", "0.004"]}
      - {name: "control_period {v}", replace: ["control_period: 0.002", "control_period: {v}"], values: ["0", "-0.002", .nan],
         expect: ["control_period"]}
      - {name: "seed {v}", replace: ["seed: 1", "seed: {v}"], values: ["-1", "1.5", "99999999999999999999999", abc],
         expect: [":6: seed: expected"]}
      - {name: mjcf that does not exist, replace: ["mjcf: teleop.xml", "mjcf: nowhere.xml"], load: "", args: [render, --scene, "{file}", --out, "{out}.png"], expect: ["nowhere.xml"], names: nowhere.xml}
      - {name: plant that does not exist, replace: ["plant: teleop_plant.yaml", "plant: nowhere.yaml"], expect: ["nowhere.yaml"], names: nowhere.yaml}
      - {name: arm file that does not exist, replace: ["arm: ../wam/leader.yaml", "arm: ../wam/nobody.yaml"], expect: ["nobody.yaml"], names: nobody.yaml}
      - {name: arm without include, drop: "include: leader_arm.xml", expect: ["include", "missing"]}
      - {name: two arms of one name, replace: ["- name: follower", "- name: leader"], expect: ["leader"]}
      - {name: arms as a mapping, replace: ["arms:\n", "arms: {}\nunused:\n"], expect: ["arms"]}
      - {name: no arms, drop: "  - name:", expect: []}
      - {name: arm item misspelled, replace: ["    include: leader_arm.xml", "    inclde: leader_arm.xml"], expect: ["inclde", "did you mean include?"]}
      - {name: seed 0, replace: ["seed: 1", "seed: 0"], accept: true, why: 0 is a valid seed}
      - {name: timestep of a whole cycle, replace: ["timestep: 0.0005", "timestep: 0.002"], accept: true, why: one substep per cycle is coarse but valid}
  - {kind: scene, file: models/scenes/door.yaml, load: scene, generic: [yaml], probes: [
       {name: "door timestep {v}", replace: ["timestep: 0.0005", "timestep: {v}"], values: [.nan, "-1"], expect: ["timestep"]}]}
  - {kind: scene, file: models/scenes/hard_contact.yaml, load: scene, generic: [yaml], probes: []}
  - {kind: scene, file: models/scenes/teleop_haptic.yaml, load: scene, generic: [yaml], probes: []}
  - {kind: plant, file: models/scenes/teleop_plant.yaml, load: plant, generic: [], probes: [
       {name: a third arm block, append: "\nthird:\n  armature: [1, 1, 1, 1]\n", expect: ["third"]}]}

  # --- scenario files -------------------------------------------------------------------------
  - kind: scenario
    file: scenarios/free_motion.yaml
    load: scenario
    generic: [yaml, size]
    probes:
      - {name: "duration {v}", replace: ["duration: 8.0", "duration: {v}"], values: ["0", "-8", .nan, .inf, eight],
         expect: ["duration"]}
      - {name: duration of ten years, replace: ["duration: 8.0", "duration: 3.2e8"], expect: ["duration"], needs: limits}
      - {name: "trials {v}", replace: ["trials: 3", "trials: {v}"], values: ["0", "-1", "1.7", "1e12", three],
         expect: [":9: trials: expected"]}
      - {name: trials 1.7, replace: ["trials: 3", "trials: 1.7"], expect: ["trials", "1.7"]}
      - {name: "force_gain {v}", replace: ["force_gain: 0.5", "force_gain: {v}"], values: ["1.5", "-0.1", .nan],
         expect: ["controller.force_gain", "expected"]}
      - {name: "acceleration_scale {v}", replace: ["acceleration_scale: 0.25", "acceleration_scale: {v}"], values: ["-1", .nan],
         expect: ["controller.estimator.acceleration_scale"]}
      - {name: estimator kind misspelled, replace: ["kind: inverse_dynamics", "kind: inverse_dynamic"], expect: ["controller.estimator.kind", "expected one of"]}
      - {name: unknown controller, replace: ["controllers: [2c-GC,", "controllers: [3c-XX,"], expect: ["3c-XX"]}
      - {name: controller twice, replace: ["controllers: [2c-GC, 2c-DC,", "controllers: [2c-GC, 2c-GC,"], expect: ["controllers[1]", "2c-GC", "listed twice"]}
      - {name: no controllers, replace: ["controllers: [2c-GC, 2c-DC, 4c-GC, 4c-DC, 2c-GC-FF, 2c-GC-LFB]", "controllers: []"], expect: ["controllers"]}
      - {name: start of 3 values, replace: ["start: [0.0, 0.8, 0.0, 1.6]", "start: [0.0, 0.8, 0.0]"], expect: ["start", "4", "3"]}
      - {name: start NaN, replace: ["start: [0.0,", "start: [.nan,"], expect: ["start[0]: expected a finite number"]}
      - {name: start outside the limits, replace: ["start: [0.0, 0.8,", "start: [0.0, 8.0,"], expect: ["start[1]", "wam_j2", "limits", "found 8"]}
      - {name: "link.delay_cycles {v}", replace: ["delay_cycles: 0", "delay_cycles: {v}"], values: ["-1", "0.5", "1e30"],
         expect: ["link.delay_cycles: expected"]}
      - {name: "link.loss {v}", replace: ["loss: 0.0", "loss: {v}"], values: ["1.5", "-0.1", .nan], expect: ["link.loss"]}
      - {name: scene that does not exist, replace: ["scene: scenes/teleop.yaml", "scene: scenes/nowhere.yaml"], load: "", args: [evaluate, "{file}", --controllers, 2c-GC, --trials, "1", --duration, "1", --out, "{out}"], expect: ["nowhere.yaml"], names: nowhere.yaml}
      - {name: kind misspelled, replace: ["kind: free_motion", "kind: free_moton"], expect: ["kind", "free_moton"]}
      - {name: amplitudes of 3 joints, replace: ["- [3.0, 6.0, 2.0, 1.5]", "- [3.0, 6.0, 2.0]"], expect: ["free_motion.amplitudes", "3"]}
      - {name: amplitude NaN, replace: ["- [3.0, 6.0, 2.0, 1.5]", "- [.nan, 6.0, 2.0, 1.5]"], expect: ["free_motion.amplitudes[0][0]"]}
      - {name: frequency negative, replace: ["frequencies: [0.5,", "frequencies: [-0.5,"], expect: ["free_motion.frequencies[0]: expected > 0 Hz, found -0.5"]}
      - {name: no magnitudes, replace: [["    - [3.0, 6.0, 2.0, 1.5]\n", ""], ["    - [6.0, 12.0, 4.0, 3.0]\n", ""]], expect: ["amplitudes"]}
      - {name: base that does not exist, prepend: "base: nowhere.yaml\n", expect: ["nowhere.yaml"], names: nowhere.yaml}
      - {name: base that is itself, prepend: "base: free_motion.yaml\n", expect: ["base"]}
      - {name: misspelled nested key, replace: ["force_gain: 0.5", "force_gian: 0.5"], expect: ["controller.force_gian: unknown key", "did you mean force_gain?"]}
      - {name: one trial, replace: ["trials: 3", "trials: 1"], accept: true, why: a single trial is a valid smoke run}
      - {name: Cf 0 (no force feedback), replace: ["force_gain: 0.5", "force_gain: 0"], accept: true, why: "Cf = 0 is the unilateral limit, in range"}
      - {name: Cf 1, replace: ["force_gain: 0.5", "force_gain: 1"], accept: true, why: "the domain's upper end"}
      - {name: duration with an exponent, replace: ["duration: 8.0", "duration: 8e0"], accept: true, why: "8e0 is 8"}
  - {kind: scenario, file: scenarios/hard_contact.yaml, load: scenario, generic: [yaml], probes: [
       {name: "weight {v}", replace: ["weights: [0.5, 1.0]", "weights: [{v}, 1.0]"], values: ["-0.5", .nan], expect: ["hard_contact.weights[0]"]},
       {name: weight link that does not exist, replace: ["weight_link: wam_tool", "weight_link: wam_toll"], expect: ["hard_contact.weight_link", "wam_toll", "its links: ", "wam_tool"]},
       {name: load time negative, replace: ["load_time: 2.0", "load_time: -2.0"], expect: ["hard_contact.load_time"]}]}
  - {kind: scenario, file: scenarios/free_motion_cf0.3.yaml, load: scenario, generic: [yaml], probes: []}
  - {kind: scenario, file: scenarios/free_motion_group.yaml, load: scenario, generic: [yaml], probes: []}
  - {kind: scenario, file: scenarios/free_motion_momentum_observer.yaml, load: scenario, generic: [yaml], probes: []}
  - {kind: scenario, file: scenarios/hard_contact_group.yaml, load: scenario, generic: [yaml], probes: []}
  - {kind: scenario, file: scenarios/paper_claims.yaml, load: claims, generic: [yaml], generic_needs: {duplicate first key: strict}, probes: []}

  # --- door -----------------------------------------------------------------------------------
  - kind: door
    file: scenarios/door.yaml
    load: door
    generic: [yaml, size]
    probes:
      - {name: "duration {v}", replace: ["duration: 24.0", "duration: {v}"], values: ["0", "-24", .nan, .inf], expect: ["duration"]}
      - {name: "operator stiffness {v}", replace: ["stiffness: 600.0", "stiffness: {v}"], values: ["-600", .nan, abc], expect: ["operator.stiffness"]}
      - {name: operator damping negative, replace: ["damping: 30.0", "damping: -30.0"], expect: ["operator.damping"]}
      - {name: operator mass negative, replace: ["mass: 1.0", "mass: -1.0"], expect: ["operator.mass"]}
      - {name: hand link that does not exist, replace: ["hand_link: wam_tool", "hand_link: wam_hand"], expect: ["operator.hand_link", "wam_hand", "its links: "]}
      - {name: waypoint of 2 coordinates, replace: ["position: [1.03, -0.20, 0.86]", "position: [1.03, -0.20]"], expect: ["operator.waypoints[0].position", "3", "2"]}
      - {name: waypoint time zero, replace: ["time: 3.0, hold: 0.5}", "time: 0.0, hold: 0.5}"], expect: ["operator.waypoints[0].time"]}
      - {name: waypoint hold negative, replace: ["time: 3.0, hold: 0.5}", "time: 3.0, hold: -0.5}"], expect: ["operator.waypoints[0].hold"]}
      - {name: waypoint key misspelled, replace: ["{name: approach,  position:", "{name: approach,  positon:"], expect: ["positon", "did you mean position?"]}
      - {name: no waypoints, drop: "    - {name:", expect: ["waypoints"]}
      - {name: release angle NaN, replace: ["release_angle: 0.45", "release_angle: .nan"], expect: ["door.release_angle: expected a finite number"]}
      - {name: open angle negative, replace: ["open_angle: 0.35", "open_angle: -0.35"], expect: ["door.open_angle"]}
      - {name: "render width {v}", replace: ["width: 640", "width: {v}"], values: ["0", "-640", "640.5"], expect: ["render.width"]}
      - {name: render width 1e9, replace: ["width: 640", "width: 1000000000"], expect: ["render.width", "1280", "found 1000000000"]}
      - {name: render fps zero, replace: ["fps: 25", "fps: 0"], expect: ["render.fps"]}
      - {name: render camera that does not exist, replace: ["camera: door ", "camera: doorz "], expect: ["render.camera", "doorz", "its cameras: ", "door_top"]}
      - {name: sweep gain above 1, replace: ["gains: [0.0,", "gains: [1.5,"], expect: ["sweep.gains[0]"]}
      - {name: sweep stiffness negative, replace: ["stiffness: [300.0,", "stiffness: [-300.0,"], expect: ["sweep.stiffness[0]"]}
      - {name: sweep of an unknown controller, replace: ["controllers: [2c-GC, 4c-GC, 4c-DC]", "controllers: [2c-GC, 9c-ZZ]"], expect: ["9c-ZZ"]}
      - {name: door kind on a trial key, append: "\ntrials: 3\n", expect: ["trials"]}
      - {name: zero play, replace: ["play: 0.005", "play: 0"], expect: [":25: door.play: expected > 0", "found 0"]}
      - {name: weightless hand, replace: ["mass: 1.0", "mass: 0.0"], accept: true, why: "the operator's hand of zero mass is the sweep's own lower end"}

  # --- identified-parameter files -------------------------------------------------------------
  - kind: params
    file: models/ident/leader.yaml
    load: params
    generic: [yaml, size]
    probes:
      - {name: "base parameter value {v}", replace: ["{name: l4y, value: -0.247673964113", "{name: l4y, value: {v}"],
         values: [.nan, .inf, -.inf, abc, "[1]"], expect: [":21: base_parameters[0].value: expected a", "found"]}
      - {name: feasible mass NaN, replace: ["11.4654458053", ".nan"], expect: ["feasible"]}
      - {name: feasible mass negative, replace: ["11.4654458053", "-11.4654458053"], expect: ["feasible"], needs: params}
      - {name: feasible inertia not positive semidefinite, replace: ["[0.281747179283,", "[-5.0,"], expect: ["feasible", "semidefinite"], needs: params}
      - {name: fingerprint of another robot, replace: ["kinematic_fingerprint: 6fb989ca9f94efa9", "kinematic_fingerprint: 0000000000000000"],
         expect: ["kinematic_fingerprint", "6fb989ca9f94efa9", "0000000000000000"]}
      - {name: no fingerprint, drop: "kinematic_fingerprint:", expect: ["kinematic_fingerprint"]}
      - {name: a base parameter missing, drop: "{name: Fv2,", expect: ["missing: Fv2", "found 25"], needs: params}
      - {name: a base parameter twice, replace: ["  - {name: Fv2,", "  - {name: Fv3, value: 1.6, std: 0.1}\n  - {name: Fv2,"], expect: ["Fv3"], needs: params}
      - {name: a base parameter of another model, replace: ["{name: l4y,", "{name: l9q,"], expect: ["l9q"]}
      - {name: terms misspelled, replace: ["terms: viscous", "terms: viscose"], expect: ["terms", "viscose"]}
      - {name: base parameters as a mapping, replace: ["base_parameters:\n", "base_parameters: {a: 1}\nignored:\n"], expect: ["base_parameters"]}
      - {name: feasible of the wrong size, replace: [", 2.01965472685, 4.02989296321]", "]"], expect: ["feasible", "44"]}
      - {name: feasible NaN, replace: ["[0.281747179283,", "[.nan,"], expect: ["feasible[0]"]}
      - {name: viscous friction negative, replace: ["{name: Fv1, value: 2.12503474116", "{name: Fv1, value: -2.12503474116"], load: params-ols, expect: ["Fv1", "-2.125", "expected >= 0"], needs: params}
      - {name: std NaN, replace: ["std: 0.000442936363682}", "std: .nan}"], expect: ["base_parameters[0]", "std"]}
      - {name: without the feasible estimate, drop: "feasible: [", accept: true, why: "`s4c identify --no-feasible` writes no feasible estimate"}
  - {kind: params, file: models/ident/follower.yaml, load: params, generic: [yaml],, probes: []}
  - {kind: params, file: models/ident/leader_coulomb.yaml, load: params, generic: [yaml],, probes: []}
  - {kind: params, file: models/ident/follower_coulomb.yaml, load: params, generic: [yaml],, probes: []}
  - {kind: params, file: models/ident/leader_haptic.yaml, load: params, generic: [yaml],, probes: []}

  # --- deployment and relay files -------------------------------------------------------------
  - kind: deploy
    file: models/deploy/leader_free_motion.yaml
    load: deploy
    generic: [yaml, size]
    probes:
      - {name: "role {v}", replace: ["role: leader", "role: {v}"], values: [leeder, "1", "[leader]"], expect: ["role", "expected"]}
      - {name: "realtime.period {v}", replace: ["period: 0.002", "period: {v}"], values: ["0", "-0.002", .nan], expect: ["realtime.period"]}
      - {name: "force_gain {v}", replace: ["force_gain: 0.5", "force_gain: {v}"], values: ["2", .nan], expect: ["controller.force_gain"]}
      - {name: link address without a port, replace: ["local: 127.0.0.1:15001", "local: 127.0.0.1"], expect: ["link.local", "127.0.0.1"]}
      - {name: link port out of range, replace: ["peer: 127.0.0.1:15002", "peer: 127.0.0.1:99999"], expect: ["link.peer", "99999"]}
      - {name: link host that is not an address, replace: ["peer: 127.0.0.1:15002", "peer: 300.1.1.1:15002"], expect: ["link.peer", "300.1.1.1"]}
      - {name: duration negative, replace: ["duration: 0 ", "duration: -1 "], expect: ["duration"]}
      - {name: duration NaN, replace: ["duration: 0 ", "duration: .nan "], expect: ["duration: expected a finite number"]}
      - {name: backend unknown, replace: ["backend: sim", "backend: simulated"], expect: ["backend", "simulated"]}
      - {name: sync pose of 3, replace: ["sync_pose: [0.0, 0.8, 0.0, 1.6]", "sync_pose: [0.0, 0.8, 0.0]"], expect: ["sync_pose", "3"]}
      - {name: sync pose NaN, replace: ["sync_pose: [0.0,", "sync_pose: [.nan,"], expect: ["sync_pose[0]"]}
      - {name: relink misspelled, replace: ["relink: auto", "relink: atuo"], expect: ["relink", "atuo"]}
      - {name: arm file that does not exist, replace: ["arm: ../wam/leader.yaml", "arm: ../wam/nobody.yaml"], expect: ["nobody.yaml"]}
      - {name: sim scenario that does not exist, replace: ["scenario: ../../scenarios/free_motion.yaml", "scenario: ../../scenarios/nowhere.yaml"], expect: ["sim.scenario", "nowhere.yaml"]}
      - {name: sim magnitude negative, replace: ["magnitude: 0", "magnitude: -1"], expect: ["sim.magnitude"]}
      - {name: sim trial 1.5, replace: ["trial: 0", "trial: 1.5"], expect: ["sim.trial: expected"]}
      - {name: scheduling of a number, replace: ["scheduling: false", "scheduling: 2"], expect: ["realtime.scheduling", "expected"]}
      - {name: operator misspelled, replace: ["operator: free_motion", "operator: free_moton"], expect: ["free_moton"]}
  - {kind: deploy, file: models/deploy/follower_free_motion.yaml, load: deploy, generic: [yaml], probes: []}
  - {kind: deploy, file: models/deploy/leader_door.yaml, load: deploy, generic: [yaml], probes: []}
  - {kind: deploy, file: models/deploy/follower_door.yaml, load: deploy, generic: [yaml], probes: []}
  - {kind: deploy, file: models/deploy/leader_hard_contact.yaml, load: deploy, generic: [yaml], probes: []}
  - {kind: deploy, file: models/deploy/follower_hard_contact.yaml, load: deploy, generic: [yaml], probes: []}
  - {kind: deploy, file: models/deploy/leader_hard_contact_group.yaml, load: deploy, generic: [yaml], probes: []}
  - {kind: deploy, file: models/deploy/follower_hard_contact_group.yaml, load: deploy, generic: [yaml], probes: []}
  # The *_barrett.yaml files name libbarrett's config in /etc/barrett, which only the arms' computer has.
  - kind: relay
    file: models/deploy/relay_probe.yaml   # no relay file ships: each probe writes the whole file
    load: relay
    probes:
      - {name: a valid relay file, text: "leader_listen: 127.0.0.1:0\nimpairment:\n  delay: 0.01\n  loss: 0.1\n  to_leader: {loss: 0.0}\n",
         accept: true, why: the documented shape (docs/relay.md)}
      - {name: "loss {v}", text: "impairment:\n  loss: {v}\n", values: ["1.5", "-0.1", .nan, abc], expect: ["impairment", "loss"]}
      - {name: "delay {v}", text: "impairment:\n  delay: {v}\n", values: ["-0.01", .inf], expect: ["impairment", "delay"]}
      - {name: corrupt bits zero, text: "impairment:\n  corrupt_bits: 0\n", expect: ["corrupt_bits"]}
      - {name: corrupt bits 1e6, text: "impairment:\n  corrupt_bits: 1000000\n", expect: ["corrupt_bits"]}
      - {name: "seed {v}", text: "impairment:\n  seed: {v}\n", values: ["-1", "1.5"], expect: ["impairment.seed: expected"]}
      - {name: to_leader loss above 1, text: "impairment:\n  to_leader: {loss: 2}\n", expect: ["to_leader", "loss"]}
      - {name: unknown direction, text: "impairment:\n  to_nowhere: {loss: 0.1}\n", expect: ["to_nowhere", "unknown key"]}
      - {name: listen address without port, text: "leader_listen: 127.0.0.1\n", expect: [":1: leader_listen: expected address:port", "127.0.0.1"]}
      - {name: listen address of words, text: "follower_listen: localhost:abc\n", expect: [":1: follower_listen: expected a port", "abc"]}
      - {name: duplicate key, text: "leader: 127.0.0.1:1\nleader: 127.0.0.1:2\n", expect: ["duplicate key"]}
      - {name: misspelled key, text: "impairement:\n  loss: 0.1\n", expect: ["impairement", "unknown key"]}
      - {name: top-level list, text: "- loss\n", expect: ["expected a mapping at the top level"]}
      - {name: binary, text: "\x01\x02\x7f: \x80\n", expect: []}

  # --- command-line flags (s4c) ---------------------------------------------------------------
  - kind: cli
    timeout: 20
    probes:
      - {name: unknown subcommand, args: [fly], expect: ["fly"]}
      - {name: unknown flag, args: [run, --durration, "1"], expect: ["--durration"]}
      - {name: "run --duration {v}", args: [run, --duration, "{v}", --out, "{out}"], values: [abc, "0"], expect: ["--duration", "{v}"]}
      - {name: "run --duration {v}", args: [run, --duration, "{v}", --out, "{out}"], values: [nan, "-1", inf],
         expect: ["--duration", "{v}"], needs: cli}
      - {name: run --duration of ten years, args: [run, --duration, "3.2e8", --out, "{out}"], expect: ["--duration"], needs: limits}
      - {name: "evaluate --trials {v}", args: [evaluate, scenarios/free_motion.yaml, --controllers, 2c-GC, --duration, "0.2", --trials, "{v}", --out, "{out}"],
         values: ["-1", "0", "1.7", abc], expect: ["--trials", "{v}"]}
      - {name: "evaluate --duration {v}", args: [evaluate, scenarios/free_motion.yaml, --controllers, 2c-GC, --trials, "1", --duration, "{v}", --out, "{out}"],
         values: [nan, "-1", inf, "0"], expect: ["--duration", "{v}"]}
      - {name: evaluate an unknown controller, args: [evaluate, scenarios/free_motion.yaml, --controllers, "9c-ZZ", --out, "{out}"], expect: ["9c-ZZ"]}
      - {name: evaluate a scenario that does not exist, args: [evaluate, scenarios/nowhere.yaml, --out, "{out}"], expect: ["nowhere.yaml"]}
      - {name: evaluate an unknown implementation, args: [evaluate, scenarios/free_motion.yaml, --implementation, "magic", --out, "{out}"], expect: ["magic"]}
      - {name: "identify --duration {v}", args: [identify, --duration, "{v}", --out, "{out}", --params-dir, "{out}/p"], values: [nan, "-5", inf],
         expect: ["--duration", "{v}"], timeout: 15}
      - {name: "identify --duration {v}", args: [identify, --duration, "{v}", --out, "{out}", --params-dir, "{out}/p"], values: ["1e9"],
         expect: ["--duration", "{v}"], needs: cli, timeout: 15}
      - {name: identify --arm misspelled, args: [identify, --arm, leeder], expect: ["--arm", "leeder"]}
      - {name: identify --friction misspelled, args: [identify, --friction, "viscose", --duration, "6", --out, "{out}"], expect: ["viscose"]}
      - {name: "identify --validation {v}", args: [identify, --validation, "{v}", --duration, "6", --out, "{out}", --params-dir, "{out}/p"], values: ["-1", "1e9"],
         expect: ["--validation"], timeout: 15}
      - {name: identify --seed -1, args: [identify, --seed, "-1", --duration, "6", --out, "{out}", --params-dir, "{out}/p"], expect: ["--seed", "-1"], timeout: 15}
      # CLI11's own conversion of a flag's text, before any Validate: the flag, its type and range, the text as typed.
      - {name: "identify --seed {v}", args: [identify, --seed, "{v}", --duration, "6", --out, "{out}", --params-dir, "{out}/p"], values: ["-1", "1.5", abc, "4294967296"],
         expect: ["--seed: expected a whole number 0 to 4294967295, found '{v}'"], timeout: 15}
      - {name: "evaluate --trials {v} (conversion)", args: [evaluate, scenarios/free_motion.yaml, --trials, "{v}", --out, "{out}"], values: ["1.5", "2x", "3000000000"],
         expect: ["--trials: expected a whole number -2147483648 to 2147483647, found '{v}'"]}
      - {name: "identify --max-evaluations {v}", args: [identify, --max-evaluations, "{v}", --out, "{out}"], values: ["1e3", ""],
         expect: ["--max-evaluations: expected a whole number", "found '{v}'"]}
      - {name: "soak --seed {v}", args: [soak, --seed, "{v}", --out, "{out}"], values: [abc, "1,2"], expect: ["--seed", "{v}"]}
      - {name: "run --duration 5s", args: [run, --duration, "5s", --out, "{out}"], expect: ["--duration: expected a number, found '5s'"]}
      - {name: "render --width 640.5", args: [render, --width, "640.5", --out, "{out}.png"], expect: ["--width", "640.5"]}
      - {name: "stability --sim-boundary-duration {v}", args: [stability, --sim-boundary-duration, "{v}", --out, "{out}"], values: [abc],
         expect: ["--sim-boundary-duration", "{v}", "0.5", "60"]}
      - {name: "sweep --magnitude {v}", args: [sweep, --magnitude, "{v}", --values, "0.5", --out, "{out}"], values: ["one", "-0.5"],
         expect: ["--magnitude: expected a whole number", "found '{v}'"]}
      - {name: "evaluate --out empty", args: [evaluate, scenarios/free_motion.yaml, --out, ""], expect: ["--out: expected a path, found ''"]}
      - {name: "identify --params-dir empty", args: [identify, --params-dir, "", --out, "{out}"], expect: ["--params-dir: expected a path, found ''"]}
      - {name: "render --scene empty", args: [render, --scene, "", --out, "{out}.png"], expect: ["--scene: expected a path, found ''"]}
      - {name: identify --source misspelled, args: [identify, --source, "truthy"], expect: ["truthy"]}
      - {name: "render --width {v}", args: [render, --width, "{v}", --out, "{out}.png"], values: ["0", "100000", abc], expect: ["--width"]}
      - {name: render an unknown camera, args: [render, --camera, "nowhere", --out, "{out}.png"], expect: ["nowhere"]}
      - {name: render --q-leader of 3, args: [render, --q-leader, "0,0,0", --out, "{out}.png"], expect: ["--q-leader", "3"]}
      - {name: render --q-leader NaN, args: [render, --q-leader, "nan,0,0,0", --out, "{out}.png"], expect: ["--q-leader", "nan"]}
      - {name: render a scene that does not exist, args: [render, --scene, "scenes/nowhere.yaml", --out, "{out}.png"], expect: ["nowhere.yaml"]}
      - {name: model info of a file that does not exist, args: [model, info, wam/nobody.yaml], expect: ["nobody.yaml"]}
      - {name: model id --q of 3, args: [model, id, wam/leader.yaml, --q, "0,0,0"], expect: ["--q", "4", "3"]}
      - {name: "model id --q {v}", args: [model, id, wam/leader.yaml, --q, "{v}"], values: ["nan,0,0,0", "abc", "0,,0,0"], expect: ["--q"]}
      - {name: model id --dq of 5, args: [model, id, wam/leader.yaml, --q, "0,0,0,0", --dq, "0,0,0,0,0"], expect: ["--dq", "4", "5"]}
      - {name: model --lock without --controlled, args: [model, info, wam/follower.urdf, --tip, wam_tool, --lock, "wam_j5=0.1"], expect: ["6 controlled joints", "wam_j5       revolute   at   0.1000"], accept: true,
         why: "the other movable joints are the controlled ones; the locked joint must show at the position asked", needs: cli}
      - {name: "model --lock {v}", args: [model, info, wam/follower.urdf, --tip, wam_tool, --controlled, "wam_j1,wam_j2,wam_j3,wam_j4", --lock, "{v}"],
         values: ["wam_j5=abc", "wam_j5", "wam_j5=nan"], expect: ["--lock"]}
      - {name: "model --lock {v}", args: [model, info, wam/follower.urdf, --tip, wam_tool, --controlled, "wam_j1,wam_j2,wam_j3,wam_j4", --lock, "{v}"],
         values: ["wam_j5=", "=0.1"], expect: ["--lock"], needs: cli}
      - {name: model --controlled of a joint that does not exist, args: [model, info, wam/leader.urdf, --tip, wam_tool, --controlled, "wam_j1,wam_j99"], expect: ["wam_j99"]}
      - {name: model --tip that does not exist, args: [model, info, wam/leader.urdf, --tip, "wam_nothing"], expect: ["wam_nothing"]}
      - {name: model base-params --friction misspelled, args: [model, base-params, wam/leader.yaml, --friction, "coulom"], expect: ["coulom"]}
      - {name: "sweep --values {v}", args: [sweep, --values, "{v}", --out, "{out}"], values: ["nan", "abc"], expect: ["--values"]}
      - {name: "sweep --values -1,2", args: [sweep, --values, "-1,2", --out, "{out}"], expect: ["--values"], needs: cli}
      - {name: sweep --parameter misspelled, args: [sweep, --parameter, "gain", --out, "{out}"], expect: ["gain"]}
      - {name: sweep an unknown controller, args: [sweep, --controller, "9c-ZZ", --out, "{out}"], expect: ["9c-ZZ"]}
      - {name: sweep --magnitude 7, args: [sweep, --magnitude, "7", --values, "0.5", --out, "{out}"], expect: ["--magnitude", "7"], needs: cli}
      - {name: "door --duration {v}", args: [door, --duration, "{v}", --no-render, --controllers, 2c-GC, --out, "{out}"], values: [nan, "-1", inf],
         expect: ["--duration", "{v}"]}
      - {name: door an unknown controller, args: [door, --controllers, "9c-ZZ", --out, "{out}"], expect: ["9c-ZZ"]}
      - {name: door an unknown camera, args: [door, --camera, "nowhere", --controllers, 2c-GC, --out, "{out}"], expect: ["nowhere"]}
      - {name: door-sweep a gain above 1, args: [door-sweep, --gains, "1.5", --out, "{out}"], expect: ["1.5"]}
      - {name: door-sweep a negative stiffness, args: [door-sweep, --stiffness, "-5", --out, "{out}"], expect: ["-5"]}
      - {name: "delay-sweep --delays {v}", args: [delay-sweep, --delays, "{v}", --out, "{out}"], values: ["3", "-2", "nan", "abc", "1e12", "600"],
         expect: ["--delays"]}
      - {name: "delay-sweep --jitter {v}", args: [delay-sweep, --jitter, "{v}", --out, "{out}"], values: ["1", "-2", "1e12"], expect: ["--jitter"]}
      - {name: "delay-sweep --loss {v}", args: [delay-sweep, --loss, "{v}", --out, "{out}"], values: ["1", "-0.1", "nan"], expect: ["--loss"]}
      - {name: delay-sweep --passivity misspelled, args: [delay-sweep, --passivity, "of", --out, "{out}"], expect: ["--passivity", "'of'"]}
      - {name: delay-sweep an unknown controller, args: [delay-sweep, --controllers, "9c-ZZ", --out, "{out}"], expect: ["9c-ZZ"]}
      - {name: delay-sweep --magnitude 7, args: [delay-sweep, --magnitude, "7", --out, "{out}"], expect: ["--magnitude", "7"]}
      - {name: delay-sweep --trials 0, args: [delay-sweep, --trials, "0", --out, "{out}"], expect: ["--trials", "0"]}
      - {name: reproduce --only misspelled, args: [reproduce, --only, "evalute", --out, "{out}"], expect: ["evalute"]}
      - {name: replay a folder that does not exist, args: [replay, "{out}/nothing"], expect: ["nothing"]}
      - {name: replay --contact-threshold NaN, args: [replay, "{out}/nothing", --contact-threshold, nan], expect: ["--contact-threshold"]}
      - {name: stability --sim-boundary -1, args: [stability, --sim-boundary, "-1", --out, "{out}"], expect: ["--sim-boundary"]}
      - {name: model info of an arm file, args: [model, info, wam/leader.yaml], accept: true, why: the documented way to inspect an arm}
      - {name: model id at home, args: [model, id, wam/leader.yaml, --q, "0,-2,0,3.13"], accept: true, why: gravity torques at the home pose}
      - {name: model id with spaces in the list, args: [model, id, wam/leader.yaml, --q, "0, -2, 0, 3.13"], accept: true, why: "a list a person types"}
      - {name: model mjcf of the follower, args: [model, mjcf, wam/follower.yaml], accept: true, why: the MJCF the sim generates}
      - {name: help, args: [--help], accept: true, why: help exits 0}

  # --- output paths ---------------------------------------------------------------------------
  - kind: output
    timeout: 30
    probes:
      - {name: render into a folder that is a file, args: [render, --out, "{outfile}/view.png"], expect: ["{outfile}"]}
      - {name: render onto a full device, args: [render, --out, /dev/full], expect: ["/dev/full"]}
      - {name: render into /proc, args: [render, --out, /proc/s4c_view.png], expect: ["/proc/s4c_view.png"]}
      - {name: render to an empty path, args: [render, --out, ""], expect: ["--out", "found ''"], needs: writers}
      - {name: run into a folder that is a file, args: [run, --duration, "0.05", --out, "{outfile}"], expect: ["{outfile}"]}
      - {name: run into /proc, args: [run, --duration, "0.05", --out, /proc/s4c_run], expect: ["/proc/s4c_run"]}
      - {name: evaluate into a folder that is a file, args: [evaluate, scenarios/free_motion.yaml, --controllers, 2c-GC, --trials, "1", --duration, "1", --out, "{outfile}"], expect: ["{outfile}"]}
      - {name: evaluate into /proc, args: [evaluate, scenarios/free_motion.yaml, --controllers, 2c-GC, --trials, "1", --duration, "1", --out, /proc/s4c_eval], expect: ["/proc/s4c_eval"]}
      - {name: door into a folder that is a file, args: [door, --no-render, --controllers, 2c-GC, --out, "{outfile}"], expect: ["{outfile}"]}
      - {name: identify params into a file, args: [identify, --duration, "6", --validation, "1", --validation-duration, "5", --no-feasible, --max-seconds, "1", --out, "{out}", --params-dir, "{outfile}"],
         expect: ["{outfile}"], timeout: 60}
      - {name: sweep into a folder that is a file, args: [sweep, --values, "0.5", --out, "{outfile}"], expect: ["{outfile}"]}
      - {name: delay-sweep into a folder that is a file, args: [delay-sweep, --controllers, 2c-GC, --delays, "0", --passivity, "off", --duration, "4", --out, "{outfile}"],
         expect: ["{outfile}"]}
      - {name: run into a new nested folder, args: [run, --duration, "0.05", --out, "{out}/a/b/c"], accept: true, why: missing parents are created}

# The tools' command-line behaviour: help, version and every documented error path, each
# checked for its message and its exit code (0 success, 1 bad data, 2 bad usage).
set(run ${CMAKE_CURRENT_SOURCE_DIR}/run.sh)
set(work ${CMAKE_CURRENT_BINARY_DIR}/work)
file(MAKE_DIRECTORY ${work})
set(golden "${STRIDER_DATA}/golden")
set(info "$<TARGET_FILE:bvh-info>")
set(edit "$<TARGET_FILE:bvh-edit>")
set(bench "$<TARGET_FILE:motion-bench>")

# A file whose Frames count promises more than the data holds, and one that is UTF-16.
file(WRITE ${work}/short.bvh "HIERARCHY\nROOT Hips\n{\n\tOFFSET 0 0 0\n\tCHANNELS 3 Xposition Yposition Zposition\n}\nMOTION\nFrames: 3\nFrame Time: 0.5\n1 2 3\n4 5 6\n")
file(WRITE ${work}/words.bvh "HIERARCHY\nROOT Hips\n{\n\tOFFSET 0 0 0\n\tCHANNELS 3 Xposition Yposition Zposition\n}\nMOTION\nFrames: 1\nFrame Time: 0.5\n1 two 3\n")

function(cli_test name command regex)
  add_test(NAME cli_${name} COMMAND ${run} "${command}")
  set_tests_properties(cli_${name} PROPERTIES PASS_REGULAR_EXPRESSION "${regex}" ${ARGN})
endfunction()

set(bvh-info_args "${golden}/cmu_131_01.bvh")
set(bvh-edit_args "${golden}/cmu_131_01.bvh -o ${work}/x.bvh")
set(motion-bench_args "bvh")
set(motion-prep_args "-o ${work}/never.bin ${golden}/cmu_131_01.bvh")
set(prep "$<TARGET_FILE:motion-prep>")
set(motion-train_args "--config ${work}/tiny_ae.json")
set(motion-eval_args "--model ${work}/none.ckpt --clips ${work}/none.bin")
set(train "$<TARGET_FILE:motion-train>")
set(eval "$<TARGET_FILE:motion-eval>")
set(motion-render_args "${golden}/cmu_131_01.bvh -o ${work}/x.png")
set(motion-repair_args "${golden}/dataset-2_run_normal_001.bvh -o ${work}/x.bvh")
set(repair "$<TARGET_FILE:motion-repair>")
set(motion-synth_args "--style elderly --path ${CMAKE_SOURCE_DIR}/samples/paths/circle.json -o ${work}/x.bvh")
set(synth "$<TARGET_FILE:motion-synth>")
foreach(tool bvh-info bvh-edit motion-bench motion-prep motion-train motion-eval motion-repair motion-synth motion-render)
  cli_test(${tool}_help "$<TARGET_FILE:${tool}> --help" "Usage: .*Example:.*exit code: 0\n")
  cli_test(${tool}_version "$<TARGET_FILE:${tool}> --version" "^${tool} \\(strider\\) ${PROJECT_VERSION}\nexit code: 0\n")
  cli_test(${tool}_unknown_option "$<TARGET_FILE:${tool}> ${${tool}_args} --bogus"
    "^error: The following arguments? (was|were) not expected: --bogus \\(see ${tool} --help\\)\nexit code: 2\n")
endforeach()

# bvh-info
cli_test(bvh-info_no_file "${info}" "^error: FILE is required.*exit code: 2\n")
cli_test(bvh-info_bad_scale "${info} --scale -1 ${golden}/cmu_131_01.bvh" "^error: --scale.*exit code: 2\n")
cli_test(bvh-info_text "${info} ${golden}/cmu_131_01.bvh"
  "joints 31 \\(root Hips\\), end sites 7, channels 96\n  frames 994 at 120 fps.*height 1\\.[0-9]+ m.*exit code: 0\n")
cli_test(bvh-info_json "${info} --json ${golden}/dataset-2_walk_normal_013.bvh"
  "\"joints\": 22,.*\"frames\": 210,.*\"unit\": \"cm\".*exit code: 0\n")
cli_test(bvh-info_json_many "${info} --json ${golden}/cmu_131_01.bvh ${golden}/dataset-2_run_normal_001.bvh"
  "^\\[\n.*\"frames\": 994.*\"frames\": 68.*\\]\nexit code: 0\n")
cli_test(bvh-info_stdin "${info} - < ${golden}/dataset-2_run_normal_001.bvh" "^<stdin>\n  joints 22.*exit code: 0\n")
cli_test(bvh-info_scale "${info} --json --scale 0.0625 ${golden}/cmu_131_01.bvh" "\"unit\": \"given\".*\"metres_per_unit\": 0\\.0625.*exit code: 0\n")
cli_test(bvh-info_missing_file "${info} ${work}/nonexistent.bvh" "^error: .*nonexistent\\.bvh: cannot open: No such file or directory\nexit code: 1\n")
cli_test(bvh-info_directory "${info} ${work}" "^error: .*work: is a directory, not a file\nexit code: 1\n")
cli_test(bvh-info_short_data "${info} ${work}/short.bvh"
  "^error: .*short\\.bvh:12:1: the file ends after 2 of the 3 frames that 'Frames:' declares\nexit code: 1\n")
cli_test(bvh-info_word_in_motion "${info} ${work}/words.bvh"
  "^error: .*words\\.bvh:10:3: expected a number in frame 1, found 'two'\nexit code: 1\n")
cli_test(bvh-info_stdin_error "printf 'HIERARCHY\\nJOINT x' | ${info} -" "^error: <stdin>:2:1: expected 'ROOT', found 'JOINT'\nexit code: 1\n")
cli_test(bvh-info_one_bad_of_two "${info} ${work}/short.bvh ${golden}/cmu_131_01.bvh"
  "error: .*short\\.bvh:12:1: .*frames 994.*exit code: 1\n")

# bvh-info and bvh-edit on the humanoid mapping: up axis, unit, bones; a non-humanoid file.
file(WRITE ${work}/chain.bvh "HIERARCHY\nROOT a\n{\n\tOFFSET 0 0 0\n\tCHANNELS 3 Xposition Yposition Zposition\n\tJOINT b\n\t{\n\t\tOFFSET 0 10 0\n\t\tCHANNELS 3 Zrotation Xrotation Yrotation\n\t\tEnd Site\n\t\t{\n\t\t\tOFFSET 0 10 0\n\t\t}\n\t}\n}\nMOTION\nFrames: 1\nFrame Time: 0.5\n0 90 0 0 0 0\n")
cli_test(bvh-info_humanoid_json "${info} --json ${golden}/cmu_131_01.bvh"
  "\"up\": \"\\+y\",.*\"humanoid\": {\n    \"up\": \"\\+y\",\n    \"metres_per_unit\": 0\\.0564.*\"forward\": \"\\+z\",.*\"LeftUpperLeg\": \"LeftHip\",.*exit code: 0\n")
cli_test(bvh-info_not_humanoid "${info} --json ${work}/chain.bvh"
  "\"humanoid\": null,\n  \"humanoid_error\": \".*chain\\.bvh: not a humanoid: no Hips: no joint has two legs and a spine hanging from it\"\n}\nexit code: 0\n")
cli_test(bvh-info_z_up_mm "${edit} ${golden}/dataset-2_walk_normal_013.bvh --up z --units mm -o - | ${info} -"
  "height 1\\.36[0-9] m \\(136[0-9]\\.?[0-9]* mm units.*up \\+z, forward -y, floor 0\\.000 m; humanoid: 21 of 22 bones mapped.*exit code: 0\n")
cli_test(bvh-edit_up_units_roundtrip "${edit} ${golden}/cmu_131_01.bvh --frames 0:60 -o ${work}/r0.bvh && ${edit} ${work}/r0.bvh --up -y --units in -o - | ${edit} - --up y --units cmu -o - | ${info} --json - | grep -c '\"up\": \"+y\"'"
  "^2\nexit code: 0\n")
cli_test(bvh-edit_bad_up "${edit} ${golden}/cmu_131_01.bvh --up w -o ${work}/x.bvh" "^error: --up: 'w' is not an axis.*exit code: 2\n")
cli_test(bvh-edit_bad_units "${edit} ${golden}/cmu_131_01.bvh --units furlong -o ${work}/x.bvh" "^error: --units: furlong not in.*exit code: 2\n")
cli_test(bvh-edit_up_not_humanoid "${edit} ${work}/chain.bvh --up z -o ${work}/never.bvh; test -e ${work}/never.bvh || echo no file"
  "^error: .*chain\\.bvh: not a humanoid: no Hips: .* \\(--up and --units need the file's own up axis and unit\\)\nno file\nexit code: 0\n")

# bvh-retarget: a Bandai walk on the CMU skeleton and back; mappings from bvh-info --json.
set(retarget "$<TARGET_FILE:bvh-retarget>")
cli_test(bvh-retarget_help "${retarget} --help" "Usage: .*--to.*--source-map.*Example:.*exit code: 0\n")
cli_test(bvh-retarget_version "${retarget} --version" "^bvh-retarget \\(strider\\) ${PROJECT_VERSION}\nexit code: 0\n")
cli_test(bvh-retarget_no_target "${retarget} ${golden}/cmu_131_01.bvh -o ${work}/x.bvh" "^error: --to is required.*exit code: 2\n")
cli_test(bvh-retarget_bandai_to_cmu "${retarget} ${golden}/dataset-2_walk_normal_013.bvh --to ${golden}/cmu_131_01.bvh -o - | ${info} -"
  "joints 31 \\(root Hips\\), end sites 7, channels 96\n  frames 210 at 30 fps.*cmu units.*up \\+y, forward \\+z.*22 of 22 bones mapped.*exit code: 0\n")
cli_test(bvh-retarget_with_maps "${info} --json ${golden}/cmu_131_01.bvh > ${work}/cmu-info.json && sed -n '/\"humanoid\": {/,/^  }/p' ${work}/cmu-info.json | sed '1s/.*/{/' > ${work}/cmu-map.json && ${retarget} ${golden}/dataset-2_run_normal_001.bvh --to ${golden}/cmu_131_01.bvh --target-map ${work}/cmu-map.json -o ${work}/run-cmu.bvh && ${info} ${work}/run-cmu.bvh"
  "frames 68 at 30 fps.*exit code: 0\n")
cli_test(bvh-retarget_bad_map "printf '{\"bones\": {\"Hips\": \"Pelvis\"}}' > ${work}/bad-map.json && ${retarget} ${golden}/cmu_131_01.bvh --to ${golden}/cmu_131_01.bvh --target-map ${work}/bad-map.json -o ${work}/never2.bvh; test -e ${work}/never2.bvh || echo no file"
  "^error: .*bad-map\\.json: mapping: Hips names joint 'Pelvis', which the file does not have\nno file\nexit code: 0\n")
cli_test(bvh-retarget_not_humanoid "${retarget} ${golden}/cmu_131_01.bvh --to ${work}/chain.bvh -o ${work}/never3.bvh"
  "^error: .*chain\\.bvh: not a humanoid: no Hips: no joint has two legs and a spine hanging from it\nexit code: 1\n")

# bvh-edit
cli_test(bvh-edit_no_output "${edit} ${golden}/cmu_131_01.bvh" "^error: --output is required.*exit code: 2\n")
cli_test(bvh-edit_bad_fps "${edit} ${golden}/cmu_131_01.bvh --fps 0 -o ${work}/x.bvh" "^error: --fps.*exit code: 2\n")
cli_test(bvh-edit_bad_range_syntax "${edit} ${golden}/cmu_131_01.bvh --frames 5 -o ${work}/x.bvh" "^error: --frames.*A:B.*exit code: 2\n")
cli_test(bvh-edit_range_outside "${edit} ${golden}/cmu_131_01.bvh --frames 0:5000 -o ${work}/x.bvh"
  "^error: .*cmu_131_01\\.bvh: frame range '0:5000' is empty or outside 0:994\nexit code: 1\n")
cli_test(bvh-edit_pipeline "${edit} ${golden}/cmu_131_01.bvh --frames 100:221 --fps 60 --mirror -o - | ${edit} - -o - | ${info} -"
  "frames 61 at 60 fps.*exit code: 0\n")
cli_test(bvh-edit_scale "${edit} ${golden}/dataset-2_run_normal_001.bvh --scale 0.01 -o - | ${info} --json -" "\"unit\": \"m\".*exit code: 0\n")
cli_test(bvh-edit_unwritable "${edit} ${golden}/cmu_131_01.bvh -o ${work}/no/such/dir/x.bvh"
  "^error: .*x\\.bvh: cannot write: directory '.*/no/such/dir' does not exist\nexit code: 1\n")
cli_test(bvh-edit_bad_input_leaves_no_file
  "rm -f ${work}/never.bvh; ${edit} ${work}/short.bvh -o ${work}/never.bvh; ls ${work}/never.bvh"
  "^error: .*short\\.bvh:12:1: .*\nls: cannot access .*never\\.bvh.*exit code: 2\n")
cli_test(bvh-edit_identity "${edit} ${golden}/cmu_131_01.bvh -o ${work}/same.bvh && ${edit} ${work}/same.bvh -o - | cmp - ${work}/same.bvh && echo identical"
  "^identical\nexit code: 0\n")

# motion-bench
cli_test(motion-bench_no_subcommand "${bench}" "^error: A subcommand is required.*exit code: 2\n")
cli_test(motion-bench_missing_data "${bench} bvh --data ${work}/nowhere"
  "^error: .*nowhere: expected bandai-locomotion/ and golden/cmu_131_01\\.bvh.*exit code: 1\n")
cli_test(motion-bench_nn_quick "${bench} nn --batch 2 --iters 2 --repeats 1 --threads 2 --json"
  "\"ae_train_step_ms\": [0-9.]+,.*\"style_transfer_ms\": [0-9.]+,.*\"gemm_gflops\": [0-9.]+,.*exit code: 0\n")
cli_test(motion-bench_nn_bad_threads "${bench} nn --threads 0" "^error: --threads.*exit code: 2\n")

# motion-prep
file(WRITE ${work}/bad_prep.json "{\"fps\": 60, \"strid\": 120}")
cli_test(motion-prep_no_input "${prep} -o ${work}/x.bin" "^error: INPUT and --output are required.*exit code: 2\n")
cli_test(motion-prep_bad_config "${prep} --config ${work}/bad_prep.json -o ${work}/x.bin ${golden}"
  "^error: .*bad_prep\.json: unknown key 'strid' in the prep config \\(fps, window, stride, [^\n]*\\)\nexit code: 1\n")
cli_test(motion-prep_misfit "${prep} --skeleton cmu -o ${work}/x.bin ${golden}/dataset-2_run_normal_001.bvh"
  "\nerror: [^\n]*dataset-2_run_normal_001[.]bvh: does not fit skeleton profile 'cmu': no joint Chest2, LeftCollar, [^\n]*RightToe\nexit code: 1\n")
cli_test(motion-prep_missing_input "${prep} -o ${work}/x.bin ${work}/nowhere" "^error: .*nowhere: no such file or directory\nexit code: 1\n")
# Sharded preparation: shards 0/3, 1/3, 2/3 of three golden takes, merged in another order, give
# the file of one run over all three, byte for byte.
set(three "${golden}/dataset-2_run_normal_001.bvh ${golden}/dataset-2_walk_elderly_001.bvh ${golden}/dataset-2_walk_normal_013.bvh")
cli_test(motion-prep_shards_merge
  "${prep} -q --force --skeleton bandai -o ${work}/whole.bin ${three} && for k in 0 1 2; do ${prep} -q --force --skeleton bandai --shard $k/3 -o ${work}/shard$k.bin ${three} || exit 1; done && ${prep} -q --force --merge -o ${work}/merged.bin ${work}/shard2.bin ${work}/shard0.bin ${work}/shard1.bin && cmp ${work}/whole.bin ${work}/merged.bin && ! cmp -s ${work}/whole.bin ${work}/shard0.bin && echo identical"
  "^identical\nexit code: 0\n")
cli_test(motion-prep_bad_shard "${prep} --shard 3/3 -o ${work}/x.bin ${golden}" "^error: --shard: '3/3' is not a shard K/N with 0 <= K < N <= 100000.*exit code: 2\n")
cli_test(motion-prep_merge_missing_shard
  "${prep} -q --force --skeleton bandai --shard 1/2 -o ${work}/half.bin ${three} && ${prep} -q --force --merge -o ${work}/x.bin ${work}/half.bin"
  "^error: the shards given are 1 of 2: each of 0 to 1 is needed exactly once\nexit code: 1\n")
cli_test(motion-prep_merge_whole "${prep} -q --force --skeleton bandai -o ${work}/whole1.bin ${golden}/dataset-2_run_normal_001.bvh && ${prep} -q --merge -o ${work}/x.bin ${work}/whole1.bin"
  "^error: .*whole1\\.bin: is a whole clip set, not a shard \\(motion-prep --shard K/N\\)\nexit code: 1\n")
cli_test(motion-prep_print_config "${prep} --print-config" "\"fps\": 60.*\"label_regex\".*exit code: 0\n")
cli_test(motion-prep_golden "${prep} -q --skeleton bandai -o ${work}/golden.bin --export-bvh ${work}/windows --stats ${golden}/dataset-2_run_normal_001.bvh ${golden}/dataset-2_walk_normal_013.bvh && ls ${work}/windows | wc -l && ${info} ${work}/windows/dataset-2_walk_normal_013_120_mirrored.bvh"
  "^2 takes, 8 windows of 240 frames at 60 fps.*walk .*\n8\n.*frames 240 at 60 fps.*exit code: 0\n")
cli_test(motion-prep_bandai "${prep} -q -o ${work}/bandai.bin --stats ${STRIDER_DATA}/bandai-locomotion && rm ${work}/bandai.bin"
  "^696 takes, 2842 windows of 240 frames at 60 fps.*\n      0    0\\.00000    0\\.07[0-9]+\n.*exit code: 0\n")

# motion-train and motion-eval, on a tiny model of two golden takes
file(WRITE ${work}/tiny_ae.json "{\"stage\": \"autoencoder\", \"data\": \"${work}/tiny.bin\", \"output\": \"${work}/tiny_ae.ckpt\", \"hidden\": 16, \"width\": 9, \"epochs\": 3, \"batch\": 4}")
file(WRITE ${work}/tiny_reg.json "{\"stage\": \"regressor\", \"data\": \"${work}/tiny.bin\", \"autoencoder\": \"${work}/tiny_ae.ckpt\", \"output\": \"${work}/tiny_model.ckpt\", \"hidden\": 16, \"width\": 9, \"epochs\": 2, \"batch\": 4}")
file(WRITE ${work}/bad_train.json "{\"stage\": \"autoencoder\", \"data\": \"x\", \"output\": \"y\", \"epoch\": 3}")
cli_test(motion-train_bad_config "${train} --config ${work}/bad_train.json" "^error: .*bad_train\\.json: unknown key 'epoch' in the training config \\(stage, data, [^\n]*\\)\nexit code: 1\n")
cli_test(motion-train_missing_config "${train}" "^error: --config is required.*exit code: 2\n")
cli_test(motion-train_eval_chain
  "${prep} -q --skeleton bandai -o ${work}/tiny.bin ${golden}/dataset-2_walk_elderly_001.bvh ${golden}/dataset-2_walk_normal_013.bvh && ${train} -q --config ${work}/tiny_ae.json && ${train} -q --config ${work}/tiny_reg.json && head -2 ${work}/tiny_model.ckpt.csv && ${eval} --model ${work}/tiny_model.ckpt --clips ${work}/tiny.bin"
  "^epoch,train_loss,validation_loss,seconds\n1,[0-9.e-]+,[0-9.e-]+,[0-9.]+\n.*\"autoencoder_mpjpe_cm\": [0-9.]+,.*\"regressor_mpjpe_cm\": [0-9.]+,.*\"mean_pose_mpjpe_cm\": [0-9.]+.*exit code: 0\n")
# The classifier stage on the tiny model: one of its two takes is held out, so one style is left.
file(WRITE ${work}/tiny_cls.json "{\"stage\": \"classifier\", \"data\": \"${work}/tiny.bin\", \"autoencoder\": \"${work}/tiny_model.ckpt\", \"output\": \"${work}/tiny_model.ckpt\", \"epochs\": 3}")
cli_test(motion-train_classifier_one_style "${train} --config ${work}/tiny_cls.json"
  "(^|\n)error: the classifier needs training windows of two style labels at least\nexit code: 1\n")
set_tests_properties(cli_motion-train_classifier_one_style PROPERTIES DEPENDS cli_motion-train_eval_chain)
cli_test(motion-train_classifier_print_config "${train} --config ${work}/tiny_cls.json --print-config"
  "\"stage\": \"classifier\".*exit code: 0\n")
cli_test(motion-eval_not_a_model "${eval} --model ${golden}/cmu_131_01.bvh --clips ${work}/tiny.bin"
  "^error: .*cmu_131_01\\.bvh: not a strider checkpoint \\(wrong magic\\); pass a \\.ckpt written by motion-train\nexit code: 1\n")

# motion-eval on BVH takes, alone and against a reference.
cli_test(motion-eval_take "${eval} ${golden}/dataset-2_walk_normal_013.bvh"
  "^\\{
  \"frames\": 210,
  \"foot_skate_cm_s\": [0-9.]+,.*\"jerk_m_s3\": [0-9.]+,
  \"foot_skate_weighted_mean_of_joints_cm_s\": [0-9.]+,
  \"foot_speed_jump_max_cm_s\": [0-9.]+,
  \"foot_skate_weighted_worst_cm_s\": [0-9.]+,
  \"foot_skate_weighted_worst_joint\": \"(left|right)_(ankle|toe)\",
  \"feet\": \\{
    \"left_ankle\": \\{
      \"skate_weighted_cm_s\": [0-9.]+,.*\"right_toe\": \\{.*
\\}
exit code: 0
")
cli_test(motion-eval_reference "${eval} ${golden}/cmu_131_01.bvh --reference ${golden}/dataset-2_walk_normal_013.bvh"
  "\"fps\": 30[.]0,
  \"mpjpe_cm\": [0-9.]+,.*\"heading_error_median_deg\": [0-9.]+,.*\"bone_direction_p99_deg\": [0-9.]+,.*\"reference\": \\{.*\"foot_skate_weighted_mean_of_joints_cm_s\": [0-9.]+,.*exit code: 0
")
set(model ${CMAKE_SOURCE_DIR}/samples/models/bandai-locomotion.ckpt)
# motion-eval --classify: the default model's classifier on a golden take, alone and as the
# posture-only baseline, and its usage errors.
cli_test(motion-eval_classify "${eval} --model ${model} --classify ${golden}/dataset-2_walk_elderly_001.bvh"
  "\"style\": \"elderly\",\n      \"style_probabilities\".*\"content\": \"walk\".*exit code: 0\n")
cli_test(motion-eval_classify_posture "${eval} --model ${model} --classify ${golden}/dataset-2_walk_elderly_001.bvh --posture normal"
  "\"posture_style\": \"normal\".*\"style\": \"[a-z]+\".*exit code: 0\n")
cli_test(motion-eval_classify_usage "${eval} --classify ${golden}/dataset-2_walk_elderly_001.bvh"
  "^error: --classify takes --model and BVH takes only\nexit code: 2\n")
cli_test(motion-eval_classify_unknown_posture "${eval} --model ${model} --classify ${golden}/dataset-2_walk_elderly_001.bvh --posture pirate"
  "^error: .*the classifier knows no style 'pirate'\nexit code: 1\n")
cli_test(motion-eval_usage "${eval}" "^error: give either TAKE \\[--reference REF\\] or --model and --clips.*exit code: 2
")
cli_test(motion-eval_both "${eval} ${golden}/cmu_131_01.bvh --model x.ckpt --clips y.bin" "^error: give either.*exit code: 2
")
cli_test(motion-eval_no_profile "${eval} ${work}/short.bvh"
  "^error: .*short[.]bvh:12:1: the file ends after 2 of the 3 frames.*exit code: 1
")

# bvh-edit --corrupt: seeded, so the same seed gives the same bytes; options need --corrupt.
cli_test(bvh-edit_corrupt_seeded
  "${edit} ${golden}/dataset-2_run_normal_001.bvh --corrupt 7 -o ${work}/c1.bvh && ${edit} ${golden}/dataset-2_run_normal_001.bvh --corrupt 7 -o ${work}/c2.bvh && cmp ${work}/c1.bvh ${work}/c2.bvh && ! cmp -s ${work}/c1.bvh ${golden}/dataset-2_run_normal_001.bvh && echo same"
  "^same
exit code: 0
")
cli_test(bvh-edit_noise_needs_corrupt "${edit} ${golden}/dataset-2_run_normal_001.bvh --noise 2 -o ${work}/c3.bvh"
  "^error: --noise requires --corrupt.*exit code: 2
")
cli_test(bvh-edit_corrupt_root_needs_corrupt "${edit} ${golden}/dataset-2_run_normal_001.bvh --corrupt-root -o ${work}/c3.bvh"
  "^error: --corrupt-root requires --corrupt.*exit code: 2
")
# The root is left alone unless asked: its values (the first six of a frame) stay as they were.
cli_test(bvh-edit_corrupt_root_opt_in
  "${edit} ${golden}/dataset-2_run_normal_001.bvh --frames 0:1 -o ${work}/c4.bvh && ${edit} ${work}/c4.bvh --corrupt 3 -o ${work}/c5.bvh && ${edit} ${work}/c4.bvh --corrupt 3 --corrupt-root -o ${work}/c6.bvh && for f in c4 c5 c6; do tail -n 1 ${work}/$f.bvh | cut -d' ' -f1-6; done | uniq | wc -l"
  "^2
exit code: 0
")

# motion-repair: both skeleton families, the report, and the error paths.
cli_test(motion-repair_bandai_report
  "${repair} ${golden}/dataset-2_walk_normal_013.bvh -o ${work}/repaired.bvh --report - -q && ${info} ${work}/repaired.bvh"
  "\"profile\": \"bandai\",.*\"iterations\": 100,.*\"projected\": \\{.*\"repaired\": \\{.*\"ms\": \\{.*\"total\": [0-9.]+.*frames 210 at 30 fps.*exit code: 0
")
cli_test(motion-repair_cmu
  "${repair} -q ${golden}/cmu_131_01.bvh -o ${work}/repaired_cmu.bvh --iterations 20 && ${info} ${work}/repaired_cmu.bvh"
  "joints 31 \\(root Hips\\), end sites 7, channels 96
  frames 994 at 120 fps.*exit code: 0
")
cli_test(motion-repair_stdin_stdout
  "${repair} -q - -o - --iterations 5 < ${golden}/dataset-2_run_normal_001.bvh | ${info} -" "^<stdin>
  joints 22.*frames 68 at 30 fps.*exit code: 0
")
# --method projection (the manifold alone) writes another take than the default robust repair.
cli_test(motion-repair_methods
  "${repair} -q ${golden}/dataset-2_run_normal_001.bvh -o ${work}/robust.bvh --report - && ${repair} -q ${golden}/dataset-2_run_normal_001.bvh -o ${work}/projection.bvh --method projection && ! cmp -s ${work}/robust.bvh ${work}/projection.bvh && echo differ"
  "\"method\": \"robust\",.*\"robust\": \\{\n    \"outlier_share\": [0-9.e-]+,\n    \"kept_residual_cm\": [0-9.]+.*differ
exit code: 0
")
cli_test(motion-repair_bad_method "${repair} ${golden}/cmu_131_01.bvh -o ${work}/x.bvh --method blend"
  "^error: --method.*exit code: 2
")
cli_test(motion-repair_no_output "${repair} ${golden}/cmu_131_01.bvh" "^error: INPUT and --output are required.*exit code: 2
")
cli_test(motion-repair_two_stdouts "${repair} ${golden}/cmu_131_01.bvh -o - --report -" "^error: --output and --report cannot both be stdout.*exit code: 2
")
cli_test(motion-repair_bad_iterations "${repair} ${golden}/cmu_131_01.bvh -o ${work}/x.bvh --iterations -3" "^error: --iterations.*exit code: 2
")
cli_test(motion-repair_missing_input "${repair} ${work}/nonexistent.bvh -o ${work}/never.bvh"
  "^error: .*nonexistent[.]bvh: cannot open: No such file or directory
exit code: 1
")
cli_test(motion-repair_not_a_model "${repair} --model ${golden}/cmu_131_01.bvh ${golden}/cmu_131_01.bvh -o ${work}/never.bvh"
  "^error: .*cmu_131_01[.]bvh: not a strider checkpoint \\(wrong magic\\).*exit code: 1
")
file(WRITE ${work}/bad_repair.json "{\"iterations\": 10, \"speed\": 2}
")
cli_test(motion-repair_bad_config "${repair} --config ${work}/bad_repair.json ${golden}/cmu_131_01.bvh -o ${work}/never.bvh"
  "^error: .*bad_repair[.]json: unknown key 'speed' in the repair config \\(method, iterations, [^\n]*, detail_threshold, outlier_turn, plant_speed, hold_sigma, still_sigma, still_reach\\)
exit code: 1
")
file(WRITE ${work}/three_joints.bvh "HIERARCHY
ROOT Hips
{
	OFFSET 0 0 0
	CHANNELS 3 Xposition Yposition Zposition
	End Site
	{
		OFFSET 0 1 0
	}
}
MOTION
Frames: 2
Frame Time: 0.5
1 2 3
4 5 6
")
cli_test(motion-repair_no_profile "${repair} ${work}/three_joints.bvh -o ${work}/never.bvh"
  "^error: .*three_joints[.]bvh: fits no skeleton profile in .*exit code: 1
")
cli_test(motion-repair_left_no_file "test ! -e ${work}/never.bvh && echo none" "^none
exit code: 0
")
set_tests_properties(cli_motion-repair_left_no_file PROPERTIES DEPENDS
  "cli_motion-repair_missing_input;cli_motion-repair_not_a_model;cli_motion-repair_bad_config;cli_motion-repair_no_profile")

# motion-synth: the README's main command, a clip's path, the style list, and the error paths.
set(paths ${CMAKE_SOURCE_DIR}/samples/paths)
# The circle (15.7 m) at the elderly walks' typical 0.71 m/s with 1 m/s^2 ramps: 22.75 s, 1365 frames.
cli_test(motion-synth_main_command
  "${synth} -q --style elderly --path ${paths}/circle.json -o ${work}/out.bvh && ${info} ${work}/out.bvh"
  "joints 22 \\(root joint_Root\\).*frames 1365 at 60 fps.*exit code: 0\n")
cli_test(motion-synth_clip_path
  "${synth} -q --content ${golden}/dataset-2_walk_elderly_001.bvh --path ${golden}/cmu_131_01.bvh -o - --style-iterations 10 --iterations 10 | ${info} -"
  "^<stdin>\n  joints 22.*frames 497 at 60 fps.*exit code: 0\n")
cli_test(motion-synth_fps
  "${synth} -q --style normal --path ${paths}/straight.json -o - --fps 30 --style-iterations 5 --iterations 5 | ${info} -"
  "^<stdin>\n  joints 22.* at 30 fps.*exit code: 0\n")
cli_test(motion-synth_list_styles "${synth} --list-styles"
  "^active  1\\.42 m/s  run 3\\.32 m/s 1\\.20 Hz, walk 1\\.42 m/s 1\\.12 Hz\nangry\ndepressed\nelderly  0\\.71 m/s  run [^\n]*\nexhausted  1\\.03 m/s [^\n]*\nhappy\nmasculine [^\n]*\nneutral\nnormal [^\n]*\nold\nsexy\nsneaky\nstrutting\nzombie\nexit code: 0\n")
cli_test(motion-synth_content_kind_needs_style "${synth} --content ${golden}/dataset-2_walk_elderly_001.bvh --content-kind run --path ${paths}/circle.json -o ${work}/never_synth.bvh"
  "^error: a content kind goes with a named style.*exit code: 2\n")
cli_test(motion-synth_unknown_kind "${synth} --style elderly --content-kind swim --path ${paths}/circle.json -o ${work}/never_synth.bvh"
  "^error: .*style 'elderly' has no content kind 'swim' \\(run, walk\\)\nexit code: 1\n")
cli_test(motion-synth_no_path "${synth} --style elderly -o ${work}/x.bvh" "^error: give --content or --style, --path and --output.*exit code: 2\n")
cli_test(motion-synth_both_styles "${synth} --style elderly --content ${golden}/cmu_131_01.bvh --path ${paths}/circle.json -o ${work}/x.bvh"
  "^error: give --content or --style.*exit code: 2\n")
cli_test(motion-synth_bad_method "${synth} --style elderly --path ${paths}/circle.json -o ${work}/x.bvh --method fast" "^error: --method.*exit code: 2\n")
cli_test(motion-synth_unknown_style "${synth} --style pirate --path ${paths}/circle.json -o ${work}/never_synth.bvh"
  "^error: .*no style 'pirate' in the style bank \\(active, angry, depressed, elderly, exhausted, happy, masculine, neutral, normal, old, sexy, sneaky, strutting, zombie\\)\nexit code: 1\n")
cli_test(motion-synth_holden_spec "${synth} --style elderly --path ${paths}/circle.json -o ${work}/never_synth.bvh --method holden"
  "^error: Holden's method takes its content from a path clip's motion.*exit code: 1\n")
file(WRITE ${work}/path_unknown.json "{\"segments\": [{\"line\": 2, \"speed\": 1}, {\"spiral\": 3, \"speed\": 1}]}\n")
file(WRITE ${work}/path_negative.json "{\"segments\": [{\"line\": 2, \"speed\": -1}]}\n")
file(WRITE ${work}/path_empty.json "{\"segments\": []}\n")
cli_test(motion-synth_path_unknown_segment "${synth} --style elderly --path ${work}/path_unknown.json -o ${work}/never_synth.bvh"
  "^error: .*path_unknown[.]json: segment 2: .*spiral.*\nexit code: 1\n")
cli_test(motion-synth_path_negative_speed "${synth} --style elderly --path ${work}/path_negative.json -o ${work}/never_synth.bvh"
  "^error: .*path_negative[.]json: segment 1: negative speed -1\nexit code: 1\n")
cli_test(motion-synth_path_empty "${synth} --style elderly --path ${work}/path_empty.json -o ${work}/never_synth.bvh"
  "^error: .*path_empty[.]json: .*segments.*\nexit code: 1\n")
# Settings are layered: defaults, then --config, then only the options typed (a typed value
# equal to the default still wins over the file).
file(WRITE ${work}/synth_holden.json "{\"method\": \"holden\", \"alpha\": 5, \"constraints\": {\"iterations\": 7}}\n")
cli_test(motion-synth_config_layers "${synth} --config ${work}/synth_holden.json --print-config"
  "\"method\": \"holden\",\n  \"style_iterations\": -1,.*\"alpha\": 5[.]0,.*\"iterations\": 7,.*exit code: 0\n")
cli_test(motion-synth_typed_beats_config
  "${synth} --config ${work}/synth_holden.json --method seed --alpha 100 --iterations 100 --print-config"
  "\"method\": \"seed\",\n  \"style_iterations\": -1,.*\"alpha\": 100[.]0,.*\"iterations\": 100,.*exit code: 0\n")
cli_test(motion-synth_nan_option "${synth} ${motion-synth_args} --alpha nan"
  "^error: --alpha: 'nan' is not a finite number.*exit code: 2\n")
cli_test(motion-repair_nan_option "${repair} ${golden}/cmu_131_01.bvh -o ${work}/never.bvh --learning-rate nan"
  "^error: --learning-rate: 'nan' is not a finite number.*exit code: 2\n")
cli_test(motion-repair_range_option "${repair} ${golden}/cmu_131_01.bvh -o ${work}/never.bvh --learning-rate 1e30"
  "^error: --learning-rate: learning_rate must be a number in \\[1e-09, 10\\], got 1e\\+30.*exit code: 2\n")
cli_test(motion-synth_left_no_file "test ! -e ${work}/never_synth.bvh && echo none" "^none\nexit code: 0\n")
set_tests_properties(cli_motion-synth_left_no_file PROPERTIES DEPENDS
  "cli_motion-synth_unknown_style;cli_motion-synth_holden_spec;cli_motion-synth_path_unknown_segment;cli_motion-synth_path_negative_speed;cli_motion-synth_path_empty")

# Machine-readable summaries of motion-prep and motion-train.
cli_test(motion-prep_json "${prep} -q --json --skeleton bandai -o ${work}/json.bin ${golden}/dataset-2_run_normal_001.bvh"
  "^\\{\n  \"output\": \"[^\"]*json[.]bin\",\n  \"takes\": 1,\n  \"windows\": 2,.*\"channels\": 73\n\\}\nexit code: 0\n")
file(WRITE ${work}/report_ae.json "{\"stage\": \"autoencoder\", \"data\": \"${work}/report.bin\", \"output\": \"${work}/report_ae.ckpt\", \"hidden\": 16, \"width\": 9, \"epochs\": 2, \"batch\": 4}")
cli_test(motion-train_report
  "${prep} -q --skeleton bandai -o ${work}/report.bin ${golden}/dataset-2_walk_elderly_001.bvh ${golden}/dataset-2_walk_normal_013.bvh && ${train} -q --config ${work}/report_ae.json --report -"
  "\"epochs\": \\[\n    \\{\n      \"epoch\": 1,\n      \"train_loss\": [0-9.e-]+,.*exit code: 0\n")

# motion-bench synth: Table 2 on the golden pair, one run per method.
cli_test(motion-bench_synth "${bench} synth --repeats 1 --json"
  "\"holden\": \\{\n      \"style_ms\": [0-9.]+,.*\"seed\": \\{\n      \"style_ms\": [0-9.]+,.*\"seed_to_holden_total\": [0-9.]+\n\\}\nexit code: 0\n")
set_tests_properties(cli_motion-bench_synth PROPERTIES ENVIRONMENT "${STRIDER_TEST_ENV}")

# The committed default model loads and reconstructs the golden Bandai takes.
cli_test(default_model_loads
  "${prep} -q --skeleton bandai -o ${work}/golden4.bin ${golden}/dataset-2_run_normal_001.bvh ${golden}/dataset-2_walk-turn-left_normal_001.bvh ${golden}/dataset-2_walk_elderly_001.bvh ${golden}/dataset-2_walk_normal_013.bvh && ${eval} --all --model ${CMAKE_SOURCE_DIR}/samples/models/bandai-locomotion.ckpt --clips ${work}/golden4.bin"
  "\"autoencoder_mpjpe_cm\": [01][.][0-9]+,.*\"regressor_mpjpe_cm\": [0-4][.][0-9]+,.*exit code: 0\n")

# motion-render: filmstrips, --curves and --loss charts; bad usage exits 2, bad data 1 and leaves no picture.
set(render "$<TARGET_FILE:motion-render>")
file(WRITE ${work}/bad_loss.csv "epoch,train_loss,validation_loss,seconds\n1,0.5,0.4,1.0\n2,abc,0.3,1.0\n")
cli_test(motion-render_bad_extension "${render} ${golden}/cmu_131_01.bvh -o ${work}/strip.jpg"
  "^error: --output: the output '[^']*strip\\.jpg' must end in \\.png, \\.svg, \\.gif or \\.webp .*exit code: 2\n")
cli_test(motion-render_no_file "${render} -o ${work}/strip.png" "^error: FILE is required, or --loss CSV.*exit code: 2\n")
cli_test(motion-render_times_zero "${render} ${golden}/cmu_131_01.bvh --times 0 -o ${work}/strip.png"
  "^error: --times: Value 0 not in range 1 to 100.*exit code: 2\n")
cli_test(motion-render_bad_view "${render} ${golden}/cmu_131_01.bvh --view sideways -o ${work}/strip.png"
  "^error: --view: unknown view 'sideways'.*exit code: 2\n")
cli_test(motion-render_bad_colour "${render} ${golden}/cmu_131_01.bvh --colors green,puce -o ${work}/strip.png"
  "^error: --colors: unknown colour 'puce'.*exit code: 2\n")
cli_test(motion-render_missing_file "${render} ${work}/nonexistent.bvh -o ${work}/strip.png"
  "^error: .*nonexistent\\.bvh: cannot open: No such file or directory\nexit code: 1\n")
cli_test(motion-render_unknown_joint
  "rm -f ${work}/never.png; ${render} ${golden}/cmu_131_01.bvh --curves Foot_L -o ${work}/never.png; ls ${work}/never.png"
  "^error: cmu_131_01\\.bvh: no joint 'Foot_L' \\(joints: Hips, LHipJoint, [^\n]*\\)\nls: cannot access .*never\\.png.*exit code: 2\n")
cli_test(motion-render_unknown_joint_exit "${render} ${golden}/cmu_131_01.bvh --curves Foot_L -o ${work}/never.png"
  "^error: cmu_131_01\\.bvh: no joint 'Foot_L' .*exit code: 1\n")
cli_test(motion-render_bad_loss_csv "${render} --loss ${work}/bad_loss.csv -o ${work}/loss.png"
  "^error: .*bad_loss\\.csv:3: expected a number for train_loss, found 'abc'\nexit code: 1\n")
cli_test(motion-render_filmstrip
  "rm -f ${work}/strip.png; ${render} ${golden}/dataset-2_walk_normal_013.bvh ${golden}/cmu_131_01.bvh --times 4 -o ${work}/strip.png && test -s ${work}/strip.png && echo written"
  "^written\nexit code: 0\n")
cli_test(motion-render_stdin_svg
  "${render} - --view front -o ${work}/stdin.svg < ${golden}/dataset-2_run_normal_001.bvh && grep -q 'profile bandai' ${work}/stdin.svg && grep -c '&lt;stdin&gt;' ${work}/stdin.svg"
  "^2\nexit code: 0\n")
cli_test(motion-render_no_profile "${render} ${work}/three_joints.bvh -o ${work}/guessed.png"
  "^strider: warning: three_joints\\.bvh: not a humanoid; units guessed from the height.*feet not marked\nexit code: 0\n")
cli_test(motion-render_curves "${render} ${golden}/dataset-2_walk_normal_013.bvh ${golden}/dataset-2_walk_elderly_001.bvh --curves Foot_L -o ${work}/curves.svg && grep -c 'Foot_L: world position' ${work}/curves.svg"
  "^1\nexit code: 0\n")
cli_test(motion-render_loss "${render} --loss ${CMAKE_SOURCE_DIR}/samples/models/bandai-locomotion.autoencoder-loss.csv -o ${work}/loss.png && test -s ${work}/loss.png && echo written"
  "^written\nexit code: 0\n")

# motion-view: one self-contained HTML page; bad usage exits 2, bad data 1 and leaves no page.
set(view "$<TARGET_FILE:motion-view>")
cli_test(motion-view_help "${view} --help" "Usage: .*Example:.*exit code: 0\n")
cli_test(motion-view_version "${view} --version" "^motion-view \\(strider\\) ${PROJECT_VERSION}\nexit code: 0\n")
cli_test(motion-view_unknown_option "${view} ${golden}/cmu_131_01.bvh -o ${work}/x.html --bogus"
  "^error: The following argument was not expected: --bogus \\(see motion-view --help\\)\nexit code: 2\n")
cli_test(motion-view_no_file "${view} -o ${work}/view.html" "^error: FILE is required \\(see motion-view --help\\)\nexit code: 2\n")
cli_test(motion-view_bad_extension "${view} ${golden}/cmu_131_01.bvh -o ${work}/view.png"
  "^error: --output: the output '.*view\\.png' must end in \\.html or \\.htm \\(see motion-view --help\\)\nexit code: 2\n")
cli_test(motion-view_bad_colour "${view} ${golden}/cmu_131_01.bvh --colors green,puce -o ${work}/view.html"
  "^error: --colors: unknown colour 'puce'.*exit code: 2\n")
cli_test(motion-view_two_stdin "${view} - - -o ${work}/view.html" "^error: '-' \\(stdin\\) can be given only once\nexit code: 2\n")
file(WRITE ${work}/huge.bvh "HIERARCHY\nROOT Hips\n{\n\tOFFSET 0 0 0\n\tCHANNELS 3 Xposition Yposition Zposition\n\tJOINT Chest\n\t{\n\t\tOFFSET 0 1e308 0\n\t\tEnd Site\n\t\t{\n\t\t\tOFFSET 0 1e308 0\n\t\t}\n\t}\n}\nMOTION\nFrames: 1\nFrame Time: 0.5\n1 2 3\n")
if(strider_view_three)
  cli_test(motion-view_not_finite "rm -f ${work}/huge.html; ${view} ${work}/huge.bvh -o ${work}/huge.html; echo rc=$?; test -e ${work}/huge.html || echo no page"
    "^error: huge\\.bvh: forward kinematics gives a position that is not finite[^\n]*\nrc=1\nno page\nexit code: 0\n")
endif()
cli_test(motion-view_missing_file "${view} ${work}/nonexistent.bvh -o ${work}/view.html"
  "^error: .*nonexistent\\.bvh: cannot open: No such file or directory\nexit code: 1\n")
cli_test(motion-view_bad_data_no_page
  "rm -f ${work}/never.html; ${view} ${golden}/cmu_131_01.bvh ${work}/short.bvh -o ${work}/never.html; ls ${work}/never.html"
  "^error: .*short\\.bvh:12:1: the file ends after 2 of the 3 frames.*\nls: cannot access .*never\\.html.*exit code: 2\n")
if(strider_view_three)  # the page needs three.js embedded (scripts/dev/setup.sh)
cli_test(motion-view_page
  "rm -f ${work}/view.html; ${view} -q ${golden}/dataset-2_walk_elderly_001.bvh - -o ${work}/view.html < ${golden}/cmu_131_01.bvh && grep -c 'id=\"strider-data\"' ${work}/view.html && grep -c 'label.:.\\\\u003cstdin>' ${work}/view.html"
  "^1\n1\nexit code: 0\n")
endif()
# motion-render animations (.gif, .webp): bad --fps and --seconds exit 2 and write nothing; a GIF is written.
cli_test(motion-render_bad_fps
  "rm -f ${work}/never.gif; ${render} ${golden}/dataset-2_run_normal_001.bvh --fps 0 -o ${work}/never.gif; ls ${work}/never.gif"
  "^error: --fps: frames per second must be a number above 0 and at most 120, found '0'.*\nls: cannot access .*never\\.gif.*exit code: 2\n")
cli_test(motion-render_nan_fps "${render} ${golden}/dataset-2_run_normal_001.bvh --fps nan -o ${work}/never.gif"
  "^error: --fps: frames per second must be a number above 0 and at most 120, found 'nan'.*exit code: 2\n")
cli_test(motion-render_gif_too_fast "${render} ${golden}/dataset-2_run_normal_001.bvh --fps 60 -o ${work}/never.gif"
  "^error: a GIF stores delays in hundredths of a second.*use at most 50 frames per second for \\.gif, or \\.webp \\(see motion-render --help\\)\nexit code: 2\n")
cli_test(motion-render_bad_seconds "${render} ${golden}/dataset-2_run_normal_001.bvh --seconds 3:1 -o ${work}/never.gif"
  "^error: --seconds: bad time range '3:1': the end is not after the start \\(use A:B in seconds, A: or :B\\).*exit code: 2\n")
cli_test(motion-render_seconds_after_end "${render} ${golden}/dataset-2_run_normal_001.bvh --seconds 5: -o ${work}/never.gif"
  "^error: the time range starts at 5\\.00 s, not before the end of the longest take \\(2\\.27 s\\).*exit code: 2\n")
cli_test(motion-render_fps_on_png "${render} ${golden}/dataset-2_run_normal_001.bvh --fps 10 -o ${work}/never.png"
  "^error: --fps is for animations: write \\.gif or \\.webp\nexit code: 2\n")
cli_test(motion-render_times_on_gif "${render} ${golden}/dataset-2_run_normal_001.bvh --times 3 -o ${work}/never.gif"
  "^error: an animation \\(.*never\\.gif\\) plays BVH files: --times, --curves and --loss draw still pictures.*exit code: 2\n")
cli_test(motion-render_gif
  "rm -f ${work}/walk.gif; ${render} ${golden}/dataset-2_walk_normal_013.bvh ${golden}/cmu_131_01.bvh --fps 10 --seconds 1:3 --height 240 -o ${work}/walk.gif && head -c 6 ${work}/walk.gif && echo && grep -c NETSCAPE2.0 ${work}/walk.gif"
  "^GIF89a\n1\nexit code: 0\n")
cli_test(motion-render_webp_overlay
  "${render} ${golden}/dataset-2_run_normal_001.bvh ${golden}/dataset-2_walk_normal_013.bvh --overlay --view top --fps 15 -o ${work}/run.webp && od -A n -c -j 8 -N 4 ${work}/run.webp"
  "W +E +B +P\n.*exit code: 0\n")
cli_test(motion-render_overlay_png
  "rm -f ${work}/overlay.png; ${render} ${golden}/dataset-2_walk_normal_013.bvh ${golden}/dataset-2_walk_elderly_001.bvh --overlay --times 3 -o ${work}/overlay.png && test -s ${work}/overlay.png && echo written"
  "^written\nexit code: 0\n")
cli_test(motion-render_threads_on_png "${render} ${golden}/dataset-2_run_normal_001.bvh --threads 2 -o ${work}/never.png"
  "^error: --threads is for animations: write \\.gif or \\.webp\nexit code: 2\n")

# --describe-config prints the settings' reference without reading a config (motion-train needs
# --config otherwise), and docs/settings.md is what the four tools print: a setting changed in a
# schema fails here until scripts/dev/describe-configs.sh has rewritten the page.
cli_test(motion-train_describe_config "${train} --describe-config"
  "^## motion-train: the training config\n\n\\| key \\| type \\| range or choices \\| default \\| meaning \\|\n.*\n\\| `seed` \\| integer \\| 0 to 18446744073709551615 \\| `1` \\|.*exit code: 0\n")
cli_test(motion-synth_describe_config "${synth} --describe-config --alpha 5"
  "\n\\| `alpha` \\| number \\| 0 to 1e\\+09 \\| `200\\.0` \\|.*\n\\| `constraints\\.weights\\.foot` \\| number .*exit code: 0\n")
cli_test(settings_reference
  "BUILD_DIR=${CMAKE_BINARY_DIR} ${CMAKE_SOURCE_DIR}/scripts/dev/describe-configs.sh ${work}/settings.md && diff ${CMAKE_SOURCE_DIR}/docs/settings.md ${work}/settings.md && echo same"
  "^same\nexit code: 0\n")

# The RAVDESS actor 01 takes in the shared data folder as a training corpus: the two sentences
# ("Kids are talking by the door", "Dogs are sitting by the door"), two repetitions each, said
# neutrally and with strong happiness or sadness. A pair is the neutral take and the expressive
# take of the same sentence and repetition: 4 happy pairs, 4 sad pairs.
#
#   exvis train configs/ravdess_actor01.yaml -e happy -o build/bundles/happy.bundle
#   exvis train configs/ravdess_actor01.yaml -e sad -o build/bundles/sad.bundle
#   exvis eval configs/ravdess_actor01.yaml
#
# File names: MM-VV-EE-II-SS-RR-AA.csv = modality, vocal channel, emotion (01 neutral, 03 happy,
# 04 sad), intensity (02 strong), statement, repetition, actor. Paths are relative to this file.
format: openface_csv
align:                  # remove head pose: every take fitted to one Procrustes mean
  fit_points: stable    # nose and eye corners, which move least with speech
  with_scale: false
pairs:
  - name: happy_s01r01
    expression: happy
    neutral: ../../shared/data/ravdess/actor01/01-01-01-01-01-01-01.csv
    expressive: ../../shared/data/ravdess/actor01/01-01-03-02-01-01-01.csv
  - name: happy_s01r02
    expression: happy
    neutral: ../../shared/data/ravdess/actor01/01-01-01-01-01-02-01.csv
    expressive: ../../shared/data/ravdess/actor01/01-01-03-02-01-02-01.csv
  - name: happy_s02r01
    expression: happy
    neutral: ../../shared/data/ravdess/actor01/01-01-01-01-02-01-01.csv
    expressive: ../../shared/data/ravdess/actor01/01-01-03-02-02-01-01.csv
  - name: happy_s02r02
    expression: happy
    neutral: ../../shared/data/ravdess/actor01/01-01-01-01-02-02-01.csv
    expressive: ../../shared/data/ravdess/actor01/01-01-03-02-02-02-01.csv
  - name: sad_s01r01
    expression: sad
    neutral: ../../shared/data/ravdess/actor01/01-01-01-01-01-01-01.csv
    expressive: ../../shared/data/ravdess/actor01/01-01-04-02-01-01-01.csv
  - name: sad_s01r02
    expression: sad
    neutral: ../../shared/data/ravdess/actor01/01-01-01-01-01-02-01.csv
    expressive: ../../shared/data/ravdess/actor01/01-01-04-02-01-02-01.csv
  - name: sad_s02r01
    expression: sad
    neutral: ../../shared/data/ravdess/actor01/01-01-01-01-02-01-01.csv
    expressive: ../../shared/data/ravdess/actor01/01-01-04-02-02-01-01.csv
  - name: sad_s02r02
    expression: sad
    neutral: ../../shared/data/ravdess/actor01/01-01-01-01-02-02-01.csv
    expressive: ../../shared/data/ravdess/actor01/01-01-04-02-02-02-01.csv

# A real happy take re-timed onto its neutral twin by DTW (same sentence, same actor), as the
# training pairs are: both takes rigidly aligned, the happy one warped frame by frame onto the
# neutral time line, written as a glTF binary and as a NumPy array (T x 68 x 3, mm).
#
#   exvis run configs/align_happy.yaml
#   exvis run configs/align_happy.yaml --set align.band=0.1
#
# Paths are relative to this file.
nodes:
  - id: neutral
    type: source.openface_csv
    params:
      path: ../../shared/data/ravdess/actor01/01-01-01-01-01-01-01.csv
      align: true
  - id: happy
    type: source.openface_csv
    params:
      path: ../../shared/data/ravdess/actor01/01-01-03-02-01-01-01.csv
      align: true
  - id: align
    type: align.dtw
    inputs: {reference: neutral.sequence, query: happy.sequence}
    params: {band: 0.0, features: centred}   # centred: movement, not the static expression
  - id: glb
    type: sink.gltf
    inputs: {sequence: align.sequence}
    params: {path: ../build/out/happy_on_neutral.glb}
  - id: npy
    type: sink.npy
    inputs: {sequence: align.sequence}
    params: {path: ../build/out/happy_on_neutral.npy, layout: points}

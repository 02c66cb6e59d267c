# A real OpenFace 2 take (RAVDESS actor 01, neutral, "Kids are talking by the door") written as
# an animated glTF binary: the take's own PCA as morph targets, exact to 1e-4 of the face's size.
#
#   exvis run configs/openface_to_glb.yaml
#   exvis run configs/openface_to_glb.yaml --set glb.mode=baked --set glb.path=take_baked.glb
#
# Paths are relative to this file: the shared data folder sits beside the repository, the output
# goes to build/out/ in the repository.
nodes:
  - id: take
    type: source.openface_csv
    params:
      path: ../../shared/data/ravdess/actor01/01-01-01-01-01-01-01.csv
      align: true             # remove head pose: only the face moves
  - id: glb
    type: sink.gltf
    inputs: {sequence: take.sequence}
    params:
      path: ../build/out/openface_01.glb
      mode: morph
      position_scale: 0.001   # OpenFace mm -> glTF metres
      camera_axes: true       # OpenFace camera coordinates (y down) -> glTF (y up)

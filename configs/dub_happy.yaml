# Dubbing: a neutral take made happy by an expression bundle, written next to the neutral take as
# glTF binaries. The head motion of the neutral take is kept: transform.expression fits each
# frame to the bundle's reference pose, transforms it and moves it back.
#
# Train the bundle first (from the repository root), then run:
#   exvis train configs/ravdess_actor01.yaml -e happy -o build/bundles/happy.bundle
#   exvis run configs/dub_happy.yaml
#   exvis run configs/dub_happy.yaml --set happy.mode=paper --set glb.path=happy_paper.glb
#
# Paths are relative to this file.
nodes:
  - id: neutral
    type: source.openface_csv
    params:
      path: ../../shared/data/ravdess/actor01/01-01-01-01-02-01-01.csv
  - id: happy
    type: transform.expression
    inputs: {sequence: neutral.sequence}
    params:
      bundle: ../build/bundles/happy.bundle
      mode: default           # the bundle's default_mode (level for `exvis train` bundles)
      reconstruction: residual
  - id: glb
    type: sink.gltf
    inputs: {sequence: happy.sequence}
    params: {path: ../build/out/dub_happy.glb}
  - id: neutral_glb
    type: sink.gltf
    inputs: {sequence: neutral.sequence}
    params: {path: ../build/out/dub_neutral.glb}
  - id: page
    type: sink.viewer
    inputs: {sequence: happy.sequence, neutral: neutral.sequence, model: happy.bundle}
    params:
      path: ../build/out/dub_happy.html   # neutral and happy side by side, with figs. 1 and 2
      axes: camera                        # OpenFace: y down, z away from the camera

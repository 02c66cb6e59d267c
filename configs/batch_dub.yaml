# Batch dubbing: the graph `exvis batch` runs once per manifest line. Each line names its neutral
# take (`input` -> neutral.path), its expression bundle (`bundle` -> happy.bundle), optionally an
# `intensity` and its `output` (-> glb.path); the rest stays as written here.
#
#   exvis batch lines.csv --config configs/batch_dub.yaml -j 2
#
# lines.csv (paths relative to the manifest's folder):
#   id,input,bundle,intensity,output
#   line_0001,takes/0001.npy,bundles/happy.bundle,1.0,out/0001.glb
#   line_0002,takes/0002.npy,bundles/happy.bundle,0.6,out/0002.glb
#
# The graph leaves neutral.path, happy.bundle and glb.path to the manifest, so `exvis validate`
# checks it only with them set: --set neutral.path=... --set happy.bundle=... --set glb.path=...
# For OpenFace CSV takes use `type: source.openface_csv` (no frame_rate); a graph whose source
# synthesizes the face from text or phones takes the manifest's `text` / `phones` column instead.
nodes:
  - id: neutral
    type: source.npy
    params: {frame_rate: 30}       # path: from the manifest's `input`
  - id: happy
    type: transform.expression
    inputs: {sequence: neutral.sequence}
    params: {mode: default}         # bundle: from the manifest's `bundle`
  - id: glb
    type: sink.gltf
    inputs: {sequence: happy.sequence}
    params:                         # path: from the manifest's `output`
      mode: morph
      tolerance: 0.001
      position_scale: 0.001         # mm -> m
      camera_axes: false            # the built-in face is y-up already

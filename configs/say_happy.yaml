# Text to a happy talking face: espeak-ng says the text (phones and voice), the viseme model
# synthesizes the neutral face, the happy bundle makes it happy, and both are written as glTF.
#
# Make the two bundles from the built-in corpus first (from the repository root), then run:
#   exvis say "Kids are talking by the door" -e happy -o build/out/say_cli.glb \
#     --save-viseme-model build/bundles/builtin.visemes --save-expressions build/bundles/builtin
#   exvis run configs/say_happy.yaml
#   exvis run configs/say_happy.yaml --set neutral.text="Bob bought a map"
#
# Paths are relative to this file.
nodes:
  - id: neutral
    type: source.synthesized
    params:
      bundle: ../build/bundles/builtin.visemes
      text: Kids are talking by the door
      wav: ../build/out/say_happy.wav
      frame_rate: 30
  - id: happy
    type: transform.expression
    inputs: {sequence: neutral.sequence}
    params:
      bundle: ../build/bundles/builtin/happy.bundle
      mode: default
  - id: glb
    type: sink.gltf
    inputs: {sequence: happy.sequence}
    params: {path: ../build/out/say_happy.glb}
  - id: neutral_glb
    type: sink.gltf
    inputs: {sequence: neutral.sequence}
    params: {path: ../build/out/say_neutral.glb}

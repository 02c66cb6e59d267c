# Smooths a face sequence with the example plugin (build it first, see CMakeLists.txt here):
#   exvis run examples/smooth_plugin/smooth.yaml --plugin build/smooth/libexvis_smooth_plugin.so \
#     --set input.path=take.npy --set output.path=smoothed.npy
nodes:
  - id: input
    type: source.npy
    params: {path: take.npy, frame_rate: 30}
  - id: smooth
    type: example.smooth
    inputs: {sequence: input.sequence}
    params: {radius: 2}
  - id: output
    type: sink.npy
    inputs: {sequence: smooth.sequence}
    params: {path: smoothed.npy}

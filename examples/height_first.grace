# examples/height_first.grace — two toy criteria registered by embed_compiler.py.
hierarchy height_first

criterion high = example.height(minimum = 20 cm)
criterion down = example.top_down()

priority 1: high
priority 2: down

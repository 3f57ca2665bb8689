"""One module per grasp format; `gracelang.io.registry` lists them."""

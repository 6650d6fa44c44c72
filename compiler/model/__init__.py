"""Physical models over the IR: momentum (compiler/model/momentum.py)."""

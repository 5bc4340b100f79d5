# Calm air, the paper's setting: every result is as without a wind group.
kind: calm

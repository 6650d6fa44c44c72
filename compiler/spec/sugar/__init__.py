"""Spec-layer sugar: shorthands a designer expects, expanded into the bodies and joints of
the spec format before the IR (`balance check --expanded` prints the expansion)."""

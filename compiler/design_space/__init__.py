"""Design-space studies (`balance study`) and manufacturing-tolerance analysis
(`balance tolerance`): docs/studies.md. An orchestration layer like the pipeline: it reads
spec files and writes values into them, so unlike compiler/studies/ (the alpha study on the
IR) it uses the spec format."""

$schema: "https://json-schema.org/draft/2020-12/schema"
title: viscoimpact pipeline configuration
description: >
  Scientific settings only (grids, tolerances).  Every level rejects unknown keys.  Checked by
  the Snakefile before any job runs; the Snakefile also checks beta_min < beta_max.
type: object
additionalProperties: false
# one section per stage, each in its own schema file beside this one
required:
  - fig1
  - fig2
  - materials
  - fig3
  - fig4
  - replication
  - measurements
  - models
  - hereditary
  - br_full
  - material
  - bench
properties:
  fig1: {$ref: "fig1.schema.yaml"}
  fig2: {$ref: "fig2.schema.yaml"}
  materials: {$ref: "materials.schema.yaml"}
  fig3: {$ref: "fig3.schema.yaml"}
  fig4: {$ref: "fig4.schema.yaml"}
  replication: {$ref: "replication.schema.yaml"}
  measurements: {$ref: "measurements.schema.yaml"}
  models: {$ref: "models.schema.yaml"}
  hereditary: {$ref: "hereditary.schema.yaml"}
  br_full: {$ref: "br_full.schema.yaml"}
  material: {$ref: "material.schema.yaml"}
  bench: {$ref: "bench.schema.yaml"}

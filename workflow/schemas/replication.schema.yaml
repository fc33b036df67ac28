$schema: "https://json-schema.org/draft/2020-12/schema"
description: >
  The replication table: every number printed in the paper that the pipeline recomputes,
  beside the recomputed value and a verdict (results/replication.csv, .md).
type: object
additionalProperties: false
required: [paper_numbers]
properties:
  paper_numbers:
    description: >
      YAML file listing each printed number with its sentence and the rule that judges it
      (viscoimpact.replication.load_paper_numbers); viscoimpact:NAME (shipped), absolute, or
      relative to the working directory (docs/paths.md).  A
      missing file stops the run before any job.
    type: string
    minLength: 1
    x-data-file: true

"""The construction plan: document model (:mod:`.schema`), conversion to the physics
(:mod:`.convert`) and the bundled presets (:mod:`.presets`)."""

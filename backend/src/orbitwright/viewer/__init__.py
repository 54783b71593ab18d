"""The viser 3D view of a plan: what is drawn (:mod:`.geometry`), how (:mod:`.scene`), and the
viser servers that give each browser tab its own view (:mod:`.hub`)."""

"""Open dynamics: plugin contributions composed into one generated, compiled and cached
right-hand side per structure (:mod:`.structure`, :mod:`.codegen`, :mod:`.compose`)."""

"""The built-in skills, one module each (registered in :data:`yori.skills.registry.REGISTRY`)."""

"""yori.skills."""

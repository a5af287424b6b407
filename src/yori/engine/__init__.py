"""yori.engine."""

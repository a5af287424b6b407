"""yori.schemas."""

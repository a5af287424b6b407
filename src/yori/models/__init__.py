"""yori.models."""

"""yori.learning."""

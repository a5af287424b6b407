"""yori.control."""

"""yori.planning."""

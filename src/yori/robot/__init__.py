"""yori.robot."""

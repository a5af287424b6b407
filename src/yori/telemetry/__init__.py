"""yori.telemetry."""

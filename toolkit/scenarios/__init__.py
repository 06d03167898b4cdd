"""Scenario files of fleets: schema, validation and the built-in scenarios."""

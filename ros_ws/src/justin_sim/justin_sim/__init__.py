"""justin_sim package."""

"""wbc_controller package."""

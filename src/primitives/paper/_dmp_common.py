"""DMP parts shared by the examples (filled in as the DMP and control pieces land)."""

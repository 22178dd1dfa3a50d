"""The arm in motion: joint commands and input shapers, integrators, the rotating arm and its
studies (Section VI of the paper as a time response)."""

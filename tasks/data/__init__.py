"""Data files shipped with the task package (a package so that wheels carry them)."""

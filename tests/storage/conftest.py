"""The storage tests' S3 server is tests/conftest.py's `s3_server` (the train tests read a run from it too)."""

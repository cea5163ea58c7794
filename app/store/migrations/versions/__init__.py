"""The revisions, oldest first by their ``down_revision`` chain (file names sort the same way)."""

"""The pipeline's files written whole or not at all, and their manifests: read by every layer."""

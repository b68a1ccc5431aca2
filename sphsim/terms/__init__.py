"""Physical terms, one file each; every pair formula lives in exactly one place."""

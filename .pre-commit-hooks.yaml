# lightable's hook for the pre-commit framework (https://pre-commit.com).
# Use it from a project's .pre-commit-config.yaml; docs/precommit.md shows
# how.  'language: system' runs the lightable already installed on PATH (it
# is a C program: the framework cannot build it for you).  The framework
# stashes unstaged changes before running hooks, so the files lightable
# reads are the staged ones.
- id: lightable-check
  name: lightable check (texture maps)
  description: >-
    Checks staged texture maps and .asset files against lightable's rules:
    diffuse too dark to light in linear space, AO baked into diffuse, blurry
    face maps, broken normal maps.  An error rule refuses the commit.
  entry: lightable check
  language: system
  files: '(?i)\.(png|jpe?g|tga|tiff?|exr|psd|bmp|hdr|dds|webp|asset)$'

# Jupyter Book 1 configuration of "Discrete Differential Geometry — an executable book".
# Build with `scripts/build-book`; the result lands in _build/html.
title: "Discrete Differential Geometry — an executable book"
author: "The ddg authors"
copyright: "2025"
logo: ""

# Only the pages listed in _toc.yml are part of the book; everything else is excluded
# explicitly as well so that Sphinx never reads stray files.
only_build_toc_files: true
exclude_patterns:
  - ".*"
  - "**/.*"
  - "_build"
  - ".venv"
  - "ddg"
  - "tests"
  - "benchmarks"
  - "node_modules"
  - "scripts"
  - "README.md"
  - "book/_extra"
  - "book/_ext"
  - "book/data"
  - "**.ipynb_checkpoints"

# Notebooks are stored without outputs and executed at every build; any error fails the build.
execute:
  execute_notebooks: force
  timeout: 300
  allow_errors: false
  raise_on_error: true
  stderr_output: remove
  run_in_temp: false

parse:
  myst_enable_extensions:
    - amsmath
    - colon_fence
    - dollarmath
    - deflist
    - substitution
  myst_dmath_double_inline: true

bibtex_bibfiles:
  - book/references.bib

html:
  favicon: book/images/favicon.svg
  use_repository_button: true
  use_issues_button: false
  use_edit_page_button: false
  # the title at the top of the sidebar already links to the first page: no second entry
  home_page_in_navbar: false
  use_multitoc_numbering: true
  extra_footer: ""
  comments:
    hypothesis: false
    utterances: false

# Links only: nothing is loaded from these services when a page is read.
launch_buttons:
  notebook_interface: classic
  binderhub_url: "https://mybinder.org"
  colab_url: "https://colab.research.google.com"
  thebe: false

repository:
  url: https://github.com/ddg-book/ddg
  branch: main
  path_to_book: ""   # the book's sources (_config.yml, _toc.yml) are at the top of the repository

latex:
  latex_engine: xelatex
  use_jupyterbook_latex: true

sphinx:
  extra_extensions:
    - sphinx_proof
    - sphinx_exercise
    - sphinx_togglebutton
  local_extensions:
    ddg_book: book/_ext
  config:
    # MathJax 4 is served from the book itself (copied by scripts/build-book into
    # book/_extra/_vendor/mathjax, published as _vendor/mathjax). The path is relative to _static.
    # Its font is served from _vendor/mathjax/fonts. Display formulas wider than the column
    # are broken into lines where it is narrow (phones), as are long inline formulas.
    # book/_ext/ddg_book.py leaves MathJax out of pages without math.
    mathjax_path: ../_vendor/mathjax/tex-chtml.js
    mathjax3_config:
      loader:
        paths:
          fonts: "[mathjax]/fonts"
      output:
        displayOverflow: linebreak
        linebreaks:
          inline: true
      options:
        # speech and Braille generation (and the explorer built on them) are off: they cost
        # seconds per page of typesetting; the assistive MathML for screen readers stays
        enableEnrichment: false
        enableSpeech: false
        enableBraille: false
        enableExplorer: false
        menuOptions:
          settings:
            enrich: false
            speech: false
            braille: false
            assistiveMml: true
    html_context:
      default_mode: light
    # One search: the button in the page header (the theme also puts a search field at the
    # top of the sidebar, a second search box on every page).
    html_sidebars:
      "**": ["navbar-logo.html", "icon-links.html", "sbt-sidebar-nav.html"]
    html_extra_path:
      - book/_extra
    nb_output_stderr: remove
    nb_execution_raise_on_error: true
    nb_merge_streams: true
    bibtex_reference_style: author_year
    # list labelled "Author et al., year" (book/_ext/ddg_book.py), as the text cites
    bibtex_default_style: author_year

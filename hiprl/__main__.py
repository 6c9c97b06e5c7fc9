"""`python -m hiprl [overrides]`: run an experiment (see hiprl.runner.app)."""

from hiprl.runner.app import main

if __name__ == "__main__":
    main()

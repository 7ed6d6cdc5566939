from eurocheck.cli import main

main()

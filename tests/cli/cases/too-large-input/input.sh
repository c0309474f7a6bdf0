# more than 16 MiB of blanks
head -c 17000000 /dev/zero | tr '\0' ' '

#!/bin/sh
# man_commands.sh TFWARP OUT: a help2man include file with a COMMANDS section holding each
# subcommand's own --help, so the man page documents every option, not only the command list.
set -eu
tfwarp=$1
out=$2
{
  echo "[COMMANDS]"
  "$tfwarp" --help | sed -n '/^Subcommands:/,$p' | awk 'NR > 1 && NF { print $1 }' | while read -r sub; do
    echo ".SS $sub"
    echo ".nf"
    # roff: a backslash is written \e; a line may not start with a dot or an apostrophe.
    "$tfwarp" "$sub" --help | sed -e 's/\\/\\e/g' -e "s/^\([.']\)/\\\\\&\1/"
    echo ".fi"
  done
} > "$out.tmp"
mv "$out.tmp" "$out"

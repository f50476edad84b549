#!/bin/bash
# The manual pages and bash completions an install puts in share/man/man1 and
# share/bash-completion/completions: one of each per tool in bin/, each page naming every option
# --help names and showing the tool's example (and, where man is installed, rendering without
# warnings); each completion valid bash that completes option names, file kinds, choice words
# and, for motion-synth --style, the model's styles. bash-completion's helpers are stood in for
# (_init_completion, _filedir) so that the test needs only bash. Usage: docs.sh BUILD_DIR SCRATCH
set -eu
build=$1 scratch=$2
rm -rf "$scratch"
prefix=$scratch/prefix
cmake --install "$build" --prefix "$prefix" >/dev/null
unset STRIDER_MODEL STRIDER_CONFIGS
fail() { echo "FAIL: $*"; exit 1; }
count=0
for tool in "$prefix"/bin/*; do
  name=$(basename "$tool")
  page=$prefix/share/man/man1/$name.1.gz
  [ -f "$page" ] || fail "no manual page for $name"
  text=$(gzip -dc "$page")
  grep -q '^\.SH EXAMPLE' <<<"$text" || fail "$name.1 has no example"
  for option in $("$tool" --help | grep -o -- '--[a-z][a-z0-9-]*' | sort -u); do
    grep -qF -- "${option//-/\\-}" <<<"$text" || fail "$name.1 lacks $option, which --help shows"
  done
  if command -v man >/dev/null; then
    warnings=$(MANWIDTH=80 man --warnings -l "$page" 2>&1 >/dev/null || true)
    [ -z "$warnings" ] || fail "man warns on $name.1: $warnings"
  fi
  completion=$prefix/share/bash-completion/completions/$name
  [ -f "$completion" ] || fail "no completion for $name"
  bash -n "$completion" || fail "$name's completion is not valid bash"
  count=$((count + 1))
done
echo "$count tools with a manual page and a completion"

# Completes the words given (the last one being typed) and prints COMPREPLY, one a line.
complete_words() {
  bash -c '
    _init_completion() { cur=${COMP_WORDS[COMP_CWORD]}; prev=${COMP_WORDS[COMP_CWORD - 1]};
      words=("${COMP_WORDS[@]}"); cword=$COMP_CWORD; }
    _filedir() { COMPREPLY+=("files:${1:-any}"); }
    source "$1"; shift
    COMP_WORDS=("$@"); COMP_CWORD=$(($# - 1))
    fn=$(complete -p "$(basename "$1")" | sed "s/.*-F \([^ ]*\) .*/\1/")
    "$fn"; printf "%s\n" "${COMPREPLY[@]}"' sh "$prefix/share/bash-completion/completions/$1" \
    "$prefix/bin/$1" "${@:2}"
}
expect() {
  local want=$1; shift
  grep -qxF -- "$want" <<<"$(complete_words "$@")" || fail "completing '$*' gives no '$want'"
}
expect elderly motion-synth --style ''
expect zombie motion-synth --style z
expect 'files:@(ckpt)' motion-synth --model ''
expect 'files:@(bvh|json)' motion-synth --path ''
expect --list-styles motion-synth --list
expect holden motion-synth --method ''
expect cm bvh-edit --units ''
expect 'files:@(bvh)' bvh-info ''
expect synth motion-bench ''
echo "completions: styles, file kinds, choices, options and subcommands"

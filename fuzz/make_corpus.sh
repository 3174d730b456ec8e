#!/bin/bash
# Rebuilds the seed corpora in fuzz/corpus/<target>/ from small crafted inputs and short
# excerpts of media/ (never from ../shared). Needs sox. Run from anywhere:
#   bash fuzz/make_corpus.sh
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
media=$here/../media
corpus=$here/corpus
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

# --- fuzz_stretch: one factor byte, then an audio file (a few thousand bytes at most).
out=$corpus/fuzz_stretch
rm -rf "$out"; mkdir -p "$out"
seed() {  # seed NAME FACTOR_BYTE_OCTAL FILE
    { printf "\\$2"; cat "$3"; } >"$out/$1"
}
sox "$media/voice.wav" -r 8000 "$tmp/voice16.wav" trim 0.5 0.15
sox "$media/clicks.wav" -r 8000 -c 2 "$tmp/clicks_st.wav" trim 0 0.1
sox "$media/tone.wav" -r 8000 -e floating-point -b 32 "$tmp/tone_f32.wav" trim 0 0.08
sox "$media/tone.wav" -r 8000 -b 24 "$tmp/tone24.wav" trim 0 0.05
sox "$media/voice.wav" -r 8000 -b 8 "$tmp/voice8.wav" trim 0.6 0.2
sox "$media/voice.wav" -r 8000 "$tmp/voice.aiff" trim 0.5 0.1
sox "$media/voice.wav" -r 8000 "$tmp/voice.flac" trim 0.5 0.2
sox -n -r 8000 -b 16 "$tmp/silence.wav" trim 0 0.05
sox -n -r 100 -b 16 "$tmp/three.wav" synth 0.03 sine 10
seed voice16_x1 200 "$tmp/voice16.wav"      # byte b: factor 2^(-2 + 4b/255); 0o200 = 128 is about 1
seed clicks_stereo_x4 377 "$tmp/clicks_st.wav"
seed tone_float_x0.25 000 "$tmp/tone_f32.wav"
seed tone24_x2 277 "$tmp/tone24.wav"
seed voice8_x0.7 140 "$tmp/voice8.wav"
seed voice_aiff_x1.2 220 "$tmp/voice.aiff"
seed voice_flac_x3.4 360 "$tmp/voice.flac"
seed silence_x2 277 "$tmp/silence.wav"
seed three_frames_x4 377 "$tmp/three.wav"
# A WAV whose data chunk claims more than the file holds.
head -c 600 "$tmp/voice16.wav" >"$tmp/cut.wav"
seed truncated_x2 277 "$tmp/cut.wav"

# --- fuzz_side_files: batch jobs, sync markers and joint groups.
out=$corpus/fuzz_side_files
rm -rf "$out"; mkdir -p "$out"
printf 'command,input,output,options\nstretch,a.wav,b.wav,--factor 2\nloop,w.bvh,l.bvh,--cycles 4 --root inplace\ncycle,w.bvh,,--json\n' >"$out/jobs.csv"
printf '# jobs\n"stretch","a b.wav","-","--report ""r.json"""\n\nsync,-,o.wav,--to ref.wav\n' >"$out/jobs_quoted.csv"
printf 'stretch,a.wav,b.wav,"--factor 2\n' >"$out/jobs_open_quote.csv"
printf 'in_s,ref_s\n0.5,0.6\n2;2.5\n# comment\n4\t5.1\n' >"$out/markers.csv"
printf '1,1\n0.5,2\n' >"$out/markers_backwards.csv"
printf '1e308,1e308\nnan,1\n' >"$out/markers_odd.csv"
printf '{"groups": {"legs": ["LeftUpLeg", "RightUpLeg"], "arms": ["LeftArm"]}}\n' >"$out/groups.json"
printf '{"legs": [], "all": ["Hips"]}' >"$out/groups_empty.json"
printf '{"legs": ["Hips", 3]}' >"$out/groups_not_names.json"

# --- fuzz_time_map: CSV and JSON time maps.
out=$corpus/fuzz_time_map
rm -rf "$out"; mkdir -p "$out"
printf 'input_s,output_s\n0,0\n1.5,2.25\n3,4.5\n' >"$out/plain.csv"
printf '# comment\r\n0;0\r\n0.5;1\r\n\r\n1\t1.2\r\n' >"$out/crlf_semicolon.csv"
printf '\xEF\xBB\xBF0 0\r1e-3 2E-3\r+2,3 # end\r' >"$out/bom_cr.csv"
printf '0.5,0.5\n0.4,0.9\n' >"$out/backwards.csv"
printf 'a,b\n0,x\n' >"$out/not_numbers.csv"
printf '{"format": "tfwarp-timemap", "version": 1, "input_seconds": 3.0, "output_seconds": 4.5,\n "points": [[0, 0], [1.5, 2.25], [3.0, 4.5]]}\n' >"$out/map.json"
printf '{"points": [[0.1, 0.2], [1e308, 1e308], [2, "3"]]}' >"$out/odd.json"
printf '{"points": []}' >"$out/empty_points.json"

# --- fuzz_bvh: small crafted files (real captures stay in ../shared).
out=$corpus/fuzz_bvh
rm -rf "$out"; mkdir -p "$out"
cat >"$out/two_joints.bvh" <<'BVH'
HIERARCHY
ROOT Hips
{
	OFFSET 0 0 0
	CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation
	JOINT Left Leg:1
	{
		OFFSET .5 -1e-05 0
		CHANNELS 3 Zrotation Yrotation Xrotation
		End Site
		{
			OFFSET 0 -2 0
		}
	}
}
MOTION
Frames: 3
Frame Time: .0083333
0 1 2 10 20 30 1 2 3
0.1 1 2 179 -179 30 1 2 3
0.2 1 2 -170 20 30 1 2 3
BVH
printf 'HIERARCHY\r\nROOT a\r\n{\r\n OFFSET 0 0 0\r\n CHANNELS 3 Xposition Yposition Zposition\r\n JOINT b\r\n {\r\n  OFFSET 1 0 0\r\n  CHANNELS 6 Xposition Yposition Zposition Xrotation Yrotation Zrotation\r\n }\r\n}\r\nMOTION\r\nFrames: 1\r\nFrame Time: 0.04\r\n1 2 3 4 5 6 7 8 9\r\n' >"$out/crlf_six_channel_joint.bvh"
printf 'HIERARCHY\nROOT r\n{\nOFFSET 0 0 0\nCHANNELS 1 Yrotation\n}\nMOTION\nFrames: 999999999999\nFrame Time: 0.01\n1\n2\n' >"$out/huge_frames.bvh"

# --- fuzz_motion_csv: curve tables.
out=$corpus/fuzz_motion_csv
rm -rf "$out"; mkdir -p "$out"
head -n 12 "$media/guide_mouth.csv" >"$out/mouth.csv"
printf 'frame,a,b\n0,1,2\n1,1.5,2.5\n2,2,3\n' >"$out/frames.csv"
printf 'time;x\r\n0;0\r\n0.04;1e-3\r\n0.08;-2\r\n' >"$out/semicolon_crlf.csv"
echo "corpus written to $corpus"

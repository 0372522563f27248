/* rtvm_comedi_probe: what comedilib reports of a Comedi device, for the RT
 * virtual machine's Comedi checks (tests/rtvm/comedi.sh). Prints one
 * "key=value" line per fact: driver and board names, and for the first
 * analog input and analog output subdevice the channel count, maxdata and
 * range 0 in volts. Then the loopback of comedi_test: each D/A channel is
 * written a distinct code and read back through the A/D channel of the same
 * number (comedi_test's A/D insn_read returns the D/A value of that channel).
 *
 * Usage: rtvm_comedi_probe [DEVICE]   (default /dev/comedi0)
 * Exit status: 0 probed and every loopback matched; 1 a read or write failed
 * or a loopback differed; 2 the device could not be opened.
 */
#include <comedilib.h>
#include <stdio.h>

enum { kMaxChannels = 32 };

static int describe(comedi_t* dev, const char* tag, int subdevice) {
  if (subdevice < 0) {
    printf("%s_subdevice=none\n", tag);
    return 0;
  }
  const int channels = comedi_get_n_channels(dev, (unsigned)subdevice);
  const lsampl_t maxdata = comedi_get_maxdata(dev, (unsigned)subdevice, 0);
  const comedi_range* range = comedi_get_range(dev, (unsigned)subdevice, 0, 0);
  printf("%s_subdevice=%d\n%s_channels=%d\n%s_maxdata=%u\n", tag, subdevice, tag, channels, tag,
         maxdata);
  printf("%s_ranges=%d\n", tag, comedi_get_n_ranges(dev, (unsigned)subdevice, 0));
  if (range != NULL) {
    printf("%s_range0_min_v=%g\n%s_range0_max_v=%g\n", tag, range->min, tag, range->max);
  }
  return channels;
}

int main(int argc, char** argv) {
  const char* path = argc > 1 ? argv[1] : "/dev/comedi0";
  comedi_t* dev = comedi_open(path);
  if (dev == NULL) {
    fprintf(stderr, "rtvm_comedi_probe: %s: %s\n", path, comedi_strerror(comedi_errno()));
    return 2;
  }
  printf("device=%s\ndriver=%s\nboard=%s\nsubdevices=%d\n", path, comedi_get_driver_name(dev),
         comedi_get_board_name(dev), comedi_get_n_subdevices(dev));
  const int ai = comedi_find_subdevice_by_type(dev, COMEDI_SUBD_AI, 0);
  const int ao = comedi_find_subdevice_by_type(dev, COMEDI_SUBD_AO, 0);
  const int ai_channels = describe(dev, "ai", ai);
  const int ao_channels = describe(dev, "ao", ao);

  int failures = 0;
  if (ai >= 0 && ao >= 0) {
    const int n = ai_channels < ao_channels ? ai_channels : ao_channels;
    const lsampl_t maxdata = comedi_get_maxdata(dev, (unsigned)ao, 0);
    int matched = 0;
    for (int ch = 0; ch < n && ch < kMaxChannels; ++ch) {
      /* Distinct codes spread over the range, so a swapped channel shows. */
      const lsampl_t code =
          (lsampl_t)(((unsigned long)maxdata * (unsigned long)(ch + 1)) / (unsigned long)(n + 1));
      lsampl_t read = 0;
      if (comedi_data_write(dev, (unsigned)ao, (unsigned)ch, 0, AREF_GROUND, code) < 0 ||
          comedi_data_read(dev, (unsigned)ai, (unsigned)ch, 0, AREF_GROUND, &read) < 0) {
        fprintf(stderr, "rtvm_comedi_probe: channel %d: %s\n", ch, comedi_strerror(comedi_errno()));
        ++failures;
        continue;
      }
      comedi_range* range = comedi_get_range(dev, (unsigned)ai, (unsigned)ch, 0);
      const double volts = range != NULL ? comedi_to_phys(read, range, maxdata) : 0.0;
      printf("loopback_%d=%u->%u (%.4f V)\n", ch, code, read, volts);
      if (read == code) {
        ++matched;
      } else {
        ++failures;
      }
    }
    printf("loopback_matched=%d/%d\n", matched, n);
  }
  comedi_close(dev);
  return failures == 0 ? 0 : 1;
}

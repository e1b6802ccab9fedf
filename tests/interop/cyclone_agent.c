/* cyclone_agent: an agent on Eclipse Cyclone DDS (C API) that plays whole
 * episodes against the stack's sim_bridge (Fast DDS), as another vendor's
 * agent would, following docs/simulator-contract.md.
 *
 *   cyclone_agent DOMAIN PREFIX EPISODES [TIMEOUT_S]
 *
 * For each RgbdFrame of the current episode (header.episode_id, seq = step)
 * it checks that the buffers agree with width and height, then answers with
 * an AgentAction naming the episode and the step: turn_left for steps 0..2,
 * move_forward for step 3, then found until the episode ends. It prints one
 * line per EpisodeStatus received:
 *   status EPISODE_ID steps=N success=0|1 reason=R spl=X
 * It creates its action writer only once its readers are matched (the
 * simulator starts on that writer). It exits 0 after EPISODES statuses, 1 on
 * timeout, 2 on bad usage, a DDS error or a malformed frame. Topics are
 * PREFIX + rgbd, action, episode_status. QoS: frames reliable + transient-local + keep-last-1 (the
 * stack's "latched" profile), action and status reliable + volatile +
 * keep-all ("command"); the writer offers XCDR1, which Fast DDS 2.9 reads.
 */
#include <errno.h>
#include <inttypes.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "dds/dds.h"

#include "AgentAction.h"
#include "Episode.h"
#include "RgbdFrame.h"

static double now_s(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + (double)ts.tv_nsec * 1e-9;
}

static dds_qos_t *qos_for(int latched, int writer) {
  dds_qos_t *qos = dds_create_qos();
  dds_qset_reliability(qos, DDS_RELIABILITY_RELIABLE, DDS_SECS(10));
  dds_qset_durability(qos, latched ? DDS_DURABILITY_TRANSIENT_LOCAL : DDS_DURABILITY_VOLATILE);
  if (latched) dds_qset_history(qos, DDS_HISTORY_KEEP_LAST, 1);
  else dds_qset_history(qos, DDS_HISTORY_KEEP_ALL, 0);
  if (writer) {
    const dds_data_representation_id_t xcdr1[] = {DDS_DATA_REPRESENTATION_XCDR1};
    dds_qset_data_representation(qos, 1, xcdr1);
  }
  return qos;
}

static dds_entity_t make_topic(dds_entity_t participant, const dds_topic_descriptor_t *desc, const char *prefix,
                               const char *name) {
  char full[512];
  snprintf(full, sizeof full, "%s%s", prefix, name);
  dds_entity_t t = dds_create_topic(participant, desc, full, NULL, NULL);
  if (t < 0) fprintf(stderr, "cyclone_agent: dds_create_topic('%s'): %s\n", full, dds_strretcode(t));
  return t;
}

/* True once `reader` is matched with at least one writer, false at the deadline. */
static int wait_matched(dds_entity_t reader, double deadline) {
  for (;;) {
    dds_subscription_matched_status_t st;
    if (dds_get_subscription_matched_status(reader, &st) == DDS_RETCODE_OK && st.current_count > 0) return 1;
    if (now_s() >= deadline) return 0;
    dds_sleepfor(DDS_MSECS(10));
  }
}

/* Find Fallen's six actions: turns, the torso down and up twice (the
   second slide up passes the top of the body's range: ignored, counted),
   a move, then claims. */
static daf_msgs_ActionType policy(uint32_t step) {
  static const daf_msgs_ActionType script[] = {daf_msgs_TURN_LEFT, daf_msgs_TURN_LEFT, daf_msgs_TURN_LEFT, daf_msgs_TORSO_DOWN,
                                               daf_msgs_TORSO_UP,  daf_msgs_TORSO_UP,  daf_msgs_MOVE_FORWARD};
  return step < sizeof script / sizeof script[0] ? script[step] : daf_msgs_FOUND;
}

static int wait_writer_matched(dds_entity_t writer, double deadline) {
  while (now_s() < deadline) {
    dds_publication_matched_status_t st;
    if (dds_get_publication_matched_status(writer, &st) == DDS_RETCODE_OK && st.current_count > 0) return 1;
    dds_sleepfor(DDS_MSECS(10));
  }
  return 0;
}

int main(int argc, char **argv) {
  if (argc < 4 || argc > 5) {
    fprintf(stderr, "usage: cyclone_agent DOMAIN PREFIX EPISODES [TIMEOUT_S]\n");
    return 2;
  }
  const long domain = strtol(argv[1], NULL, 10), episodes = strtol(argv[3], NULL, 10);
  const double timeout_s = argc == 5 ? strtod(argv[4], NULL) : 60.0;
  if (domain < 0 || domain > 232 || episodes < 1 || !(timeout_s > 0)) {
    fprintf(stderr, "cyclone_agent: DOMAIN 0..232, EPISODES >= 1, TIMEOUT_S > 0\n");
    return 2;
  }
  const char *prefix = argv[2];
  const double deadline = now_s() + timeout_s;

  dds_entity_t participant = dds_create_participant((dds_domainid_t)domain, NULL, NULL);
  if (participant < 0) {
    fprintf(stderr, "cyclone_agent: dds_create_participant: %s\n", dds_strretcode(participant));
    return 2;
  }
  dds_entity_t t_rgbd = make_topic(participant, &daf_msgs_RgbdFrame_desc, prefix, "rgbd");
  dds_entity_t t_action = make_topic(participant, &daf_msgs_AgentAction_desc, prefix, "action");
  dds_entity_t t_status = make_topic(participant, &daf_msgs_EpisodeStatus_desc, prefix, "episode_status");
  if (t_rgbd < 0 || t_action < 0 || t_status < 0) return 2;
  dds_qos_t *latched = qos_for(1, 0), *command_r = qos_for(0, 0), *command_w = qos_for(0, 1);
  dds_entity_t frames = dds_create_reader(participant, t_rgbd, latched, NULL);
  dds_entity_t statuses = dds_create_reader(participant, t_status, command_r, NULL);
  if (frames < 0 || statuses < 0) {
    fprintf(stderr, "cyclone_agent: cannot create the readers\n");
    return 2;
  }
  /* The simulator starts when it sees a writer on action, and the status is
   * volatile: the readers must be matched first, or a short episode's status
   * can be sent before the simulator knows this agent listens. */
  if (!wait_matched(frames, deadline) || !wait_matched(statuses, deadline)) {
    fprintf(stderr, "cyclone_agent: timeout: the simulator's rgbd or episode_status writer was not discovered\n");
    return 1;
  }
  dds_entity_t actions = dds_create_writer(participant, t_action, command_w, NULL);
  dds_delete_qos(latched);
  dds_delete_qos(command_r);
  dds_delete_qos(command_w);
  if (actions < 0) {
    fprintf(stderr, "cyclone_agent: cannot create the action writer: %s\n", dds_strretcode(actions));
    return 2;
  }
  /* Joining mid-episode, the latched frame of the current step comes at once:
   * an answer written before the simulator's action reader has matched this
   * writer is lost (the action is volatile). */
  if (!wait_writer_matched(actions, deadline)) {
    fprintf(stderr, "cyclone_agent: timeout: the simulator's action reader was not discovered\n");
    return 1;
  }
  dds_entity_t waitset = dds_create_waitset(participant);
  dds_entity_t c_frames = dds_create_readcondition(frames, DDS_ANY_STATE);
  dds_entity_t c_status = dds_create_readcondition(statuses, DDS_ANY_STATE);
  dds_waitset_attach(waitset, c_frames, 0);
  dds_waitset_attach(waitset, c_status, 1);

  long done = 0;
  uint64_t answered_episode = 0;
  int64_t answered_step = -1;
  int rc = 1;
  while (done < episodes) {
    void *samples[1] = {NULL};
    dds_sample_info_t info;
    dds_return_t n = dds_take(frames, samples, &info, 1, 1);
    if (n > 0 && info.valid_data) {
      const daf_msgs_RgbdFrame *f = samples[0];
      const uint64_t episode = f->header.episode_id;
      const uint32_t step = f->header.seq, pixels = f->width * f->height;
      if (f->rgb._length != 3u * pixels || f->depth._length != pixels) {
        fprintf(stderr, "cyclone_agent: frame %" PRIu32 " of %u x %u has %u rgb bytes and %u depths\n", step, f->width,
                f->height, f->rgb._length, f->depth._length);
        dds_return_loan(frames, samples, n);
        rc = 2;
        break;
      }
      if (episode != answered_episode || (int64_t)step > answered_step) {
        daf_msgs_AgentAction a;
        memset(&a, 0, sizeof a);
        a.header.frame_id = "cyclone_agent";
        a.header.episode_id = episode;
        a.header.seq = step;
        a.step = step;
        a.action = policy(step);
        dds_return_t w = dds_write(actions, &a);
        if (w != DDS_RETCODE_OK) {
          fprintf(stderr, "cyclone_agent: dds_write: %s\n", dds_strretcode(w));
          dds_return_loan(frames, samples, n);
          rc = 2;
          break;
        }
        answered_episode = episode;
        answered_step = step;
      }
    }
    if (n > 0) dds_return_loan(frames, samples, n);
    n = dds_take(statuses, samples, &info, 1, 1);
    if (n > 0 && info.valid_data) {
      const daf_msgs_EpisodeStatus *s = samples[0];
      printf("status %" PRIu64 " steps=%u success=%d reason=%s spl=%.6f\n", s->header.episode_id, s->steps, s->success ? 1 : 0,
             s->reason ? s->reason : "", s->metrics.spl);
      fflush(stdout);
      ++done;
    }
    if (n > 0) dds_return_loan(statuses, samples, n);
    if (done >= episodes) {
      rc = 0;
      break;
    }
    const double left = deadline - now_s();
    if (left <= 0) {
      fprintf(stderr, "cyclone_agent: timeout after %ld of %ld episodes\n", done, episodes);
      break;
    }
    dds_waitset_wait(waitset, NULL, 0, left < 0.1 ? (dds_duration_t)(left * 1e9) : DDS_MSECS(100));
  }
  dds_delete(participant);
  return rc;
}
